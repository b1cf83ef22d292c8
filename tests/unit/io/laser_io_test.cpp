#include "headway/io/laser_io.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include "headway/io/error.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

using testing::TempDir;
using testing::WriteText;

std::string Flaser(int n, double range, double x, double stamp) {
  std::string line = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) line += " " + std::to_string(range);
  line += " " + std::to_string(x) + " 0 0 " + std::to_string(x + 0.1) + " 0 0 " +
          std::to_string(stamp) + " host " + std::to_string(stamp) + "\n";
  return line;
}

TEST(Carmen, ParsesFlaserAndOdom) {
  TempDir dir;
  WriteText(dir / "a.log", "# header\nPARAM robot_x 1 host 0\n" + Flaser(181, 2.0, 0.0, 1.0) +
                               "ODOM 0.5 0.25 0.1 0 0 0 1.5 host 1.5\n" +
                               Flaser(180, 81.91, 1.0, 2.0) + "NEFF 3 0 host 0\n");
  const LaserLog log = ReadCarmenLog(dir / "a.log");
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_FALSE(log.renumbered);
  const auto& s0 = log.scans[0];
  EXPECT_NEAR(s0.angle_min, -M_PI / 2, 1e-12);
  EXPECT_NEAR(s0.angle_increment, M_PI / 180, 1e-12);  // 181 beams: pi / (n - 1)
  EXPECT_NEAR(s0.Angle(180), M_PI / 2, 1e-12);
  EXPECT_NEAR(log.scans[1].angle_increment, M_PI / 180, 1e-12);  // 180 beams: pi / n
  EXPECT_EQ(s0.Points().size(), 181u);
  EXPECT_TRUE(log.scans[1].Points().empty());  // 81.91 is no return
  EXPECT_NEAR(log.scans[1].pose->x(), 1.0, 1e-12);
  EXPECT_NEAR(log.scans[1].odometry->x(), 1.1, 1e-12);
  ASSERT_EQ(log.odometry.size(), 1u);
  EXPECT_NEAR(log.odometry[0].pose.y(), 0.25, 1e-12);
}

TEST(Carmen, BrokenStampsAreNumbered) {
  TempDir dir;
  WriteText(dir / "a.log", Flaser(4, 1, 0, 5.0) + Flaser(4, 1, 0, 5.0) + Flaser(4, 1, 0, 4.0));
  const LaserLog log = ReadCarmenLog(dir / "a.log");
  EXPECT_TRUE(log.renumbered);
  EXPECT_NE(log.note.find("numbered"), std::string::npos);
  EXPECT_DOUBLE_EQ(log.scans[2].stamp, 0.4);
}

TEST(Carmen, ReadsGzip) {
  TempDir dir;
  const std::string text = Flaser(10, 1.5, 0, 1.0) + Flaser(10, 1.5, 0.2, 1.2);
  gzFile gz = gzopen((dir / "a.log.gz").c_str(), "wb");
  gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
  gzclose(gz);
  EXPECT_EQ(ReadCarmenLog(dir / "a.log.gz").scans.size(), 2u);
  // A truncated gzip stream is an error, not a short log.
  const std::string bytes = testing::ReadText(dir / "a.log.gz");
  WriteText(dir / "cut.log.gz", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(ReadCarmenLog(dir / "cut.log.gz"), DataError);
}

TEST(Carmen, BadInput) {
  TempDir dir;
  WriteText(dir / "a.log", "FLASER 5 1 2 3\n");
  testing::ExpectErrorContaining<DataError>([&] { ReadCarmenLog(dir / "a.log"); },
                                            "a.log:1: expected at least");
  WriteText(dir / "a.log", "FLASER -3\n");
  EXPECT_THROW(ReadCarmenLog(dir / "a.log"), DataError);
  WriteText(dir / "a.log", "PARAM x 1\n");
  EXPECT_THROW(ReadCarmenLog(dir / "a.log"), DataError);  // no scans
  WriteText(dir / "a.log", Flaser(3, 1, 0, 1).replace(9, 1, "x"));
  EXPECT_THROW(ReadCarmenLog(dir / "a.log"), DataError);
  // More readings than the count: with host and logger stamp the line is two tokens too long;
  // without them a number stands where the host name goes. Either would read ranges as poses.
  const std::string five = Flaser(5, 1.0, 0.0, 1.0);
  WriteText(dir / "a.log", "FLASER 3" + five.substr(std::string("FLASER 5").size()));
  testing::ExpectErrorContaining<DataError>([&] { ReadCarmenLog(dir / "a.log"); },
                                            "a.log:1: FLASER: its count of readings");
  WriteText(dir / "a.log", "FLASER 3 1 1 1 1 1 0 0 0 0 0 0 7.5\n");
  testing::ExpectErrorContaining<DataError>([&] { ReadCarmenLog(dir / "a.log"); },
                                            "where the host name goes");
  // Without host and logger stamp the line is still read.
  WriteText(dir / "a.log", "FLASER 3 1 1 1 0 0 0 0 0 0 7.5\n");
  EXPECT_EQ(ReadCarmenLog(dir / "a.log").scans.size(), 1u);
}

TEST(LaserTxt, RoundTripAndBadInput) {
  TempDir dir;
  std::vector<core::LaserScan> scans(2);
  for (int k = 0; k < 2; ++k) {
    scans[k].stamp = 10.0 + 0.05 * k;
    scans[k].angle_min = -2.356;
    scans[k].angle_increment = 0.00872665;
    scans[k].range_min = 0.1;
    scans[k].range_max = 30.0;
    scans[k].ranges = {1.0f, 2.5f, 30.0f, 0.05f};
  }
  WriteLaserTxt(dir / "laser.txt", scans);
  const auto back = ReadLaserTxt(dir / "laser.txt");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back[1].stamp, 10.05, 1e-9);
  EXPECT_NEAR(back[0].angle_increment, 0.00872665, 1e-9);
  EXPECT_EQ(back[0].ranges.size(), 4u);
  EXPECT_EQ(back[0].Points().size(), 2u);  // 30 is no return, 0.05 below range_min
  EXPECT_EQ(ReadLaserInput(dir.path()).scans.size(), 2u);
  WriteText(dir / "bad.txt", "1 0 0.1 0 30 3 1 2\n");
  EXPECT_THROW(ReadLaserTxt(dir / "bad.txt"), DataError);
  WriteText(dir / "bad.txt", "1 0 0.1 0 30 1 1\n1 0 0.1 0 30 1 1\n");
  EXPECT_THROW(ReadLaserTxt(dir / "bad.txt"), DataError);
  WriteText(dir / "bad.txt", "1 0 0.1 0 30 1 nan\n");
  EXPECT_THROW(ReadLaserTxt(dir / "bad.txt"), DataError);
  // angle_increment 0 puts every beam at one angle; more than a full turn is no scan either.
  WriteText(dir / "bad.txt", "1 0 0 0 30 3 1 2 3\n");
  try {
    ReadLaserTxt(dir / "bad.txt");
    ADD_FAILURE() << "angle_increment 0 accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:1: angle_increment is 0"), std::string::npos)
        << e.what();
  }
  WriteText(dir / "bad.txt", "1 0 4 0 30 3 1 2 3\n");
  EXPECT_THROW(ReadLaserTxt(dir / "bad.txt"), DataError);
  // A UTF-8 byte order mark before the first line is accepted.
  WriteText(dir / "bom.txt",
            "\xEF\xBB\xBF"
            "1 0 0.1 0 30 1 1\n");
  EXPECT_EQ(ReadLaserTxt(dir / "bom.txt").size(), 1u);
}

TEST(Carmen, WrittenLogReadsBack) {
  TempDir dir;
  std::vector<core::LaserScan> scans(2);
  for (int k = 0; k < 2; ++k) {
    scans[k].stamp = 3.0 + 0.2 * k;
    scans[k].angle_min = -2.0;
    scans[k].angle_increment = 0.01;
    scans[k].range_min = 0.1;
    scans[k].range_max = 40.0;
    scans[k].ranges = {1.25f, 45.0f, 0.05f, 7.5f};
    scans[k].pose = core::Pose2(1.5 * k, -2.0, 0.3);
  }
  scans[1].odometry = core::Pose2(4.0, 5.0, -0.1);
  WriteCarmenLog(dir / "out.log", scans);
  const LaserLog back = ReadCarmenLog(dir / "out.log");
  ASSERT_EQ(back.scans.size(), 2u);
  const core::LaserScan& s = back.scans[1];
  EXPECT_NEAR(s.stamp, 3.2, 1e-9);
  EXPECT_NEAR(s.angle_min, -2.0, 1e-9);
  EXPECT_NEAR(s.angle_increment, 0.01, 1e-9);
  EXPECT_NEAR(s.range_max, 40.0, 1e-9);
  ASSERT_EQ(s.Points().size(), 2u);  // 45 m is no return, 0.05 m below the minimum
  EXPECT_NEAR(s.Points()[1].norm(), 7.5, 1e-4);
  EXPECT_NEAR(s.pose->x(), 1.5, 1e-6);
  EXPECT_NEAR(s.pose->theta(), 0.3, 1e-8);
  EXPECT_NEAR(s.odometry->y(), 5.0, 1e-6);
  EXPECT_NEAR(back.scans[0].odometry->x(), 0.0, 1e-12);  // none given
}

TEST(Carmen, RealLogs) {
  HEADWAY_REQUIRE_DATA(intel, "laser/intel-corrected.log.gz");
  const LaserLog a = ReadCarmenLog(intel);
  EXPECT_EQ(a.scans.size(), 910u);
  // intel's stamps step back four times (scans 295, 601, 627, 725): numbered, as DESIGN.md says.
  EXPECT_TRUE(a.renumbered);
  EXPECT_EQ(a.scans[0].ranges.size(), 180u);
  HEADWAY_REQUIRE_DATA(csail, "laser/csail-corrected.log.gz");
  const LaserLog b = ReadCarmenLog(csail);
  EXPECT_EQ(b.scans.size(), 406u);
  EXPECT_TRUE(b.renumbered);
  EXPECT_EQ(b.scans[0].ranges.size(), 361u);
  EXPECT_NEAR(b.scans[0].angle_increment, M_PI / 360, 1e-12);
  HEADWAY_REQUIRE_DATA(raw, "laser/mit-csail-raw.clf.gz");
  const LaserLog c = ReadCarmenLog(raw);
  EXPECT_EQ(c.scans.size(), 1988u);
  EXPECT_FALSE(c.renumbered);
}

}  // namespace
}  // namespace headway::io
