#include "headway/io/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "headway/io/error.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

using namespace std::string_literals;
using testing::TempDir;
using testing::WriteText;

TEST(TumTrajectory, RoundTrip) {
  TempDir dir;
  const core::Trajectory t = testing::MakeTrajectory(50);
  WriteTumTrajectory(dir / "t.txt", t);
  const core::Trajectory back = ReadTumTrajectory(dir / "t.txt");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].stamp, t[i].stamp, 1e-6);
    testing::ExpectPoseNear(back[i].pose, t[i].pose, 1e-8, 1e-8);
  }
}

// Issue 12, case 2: a non-finite pose is never written; the target stays as it was.
TEST(TumTrajectory, NeverWritesANonFinitePose) {
  TempDir dir;
  WriteText(dir / "t.txt", "kept\n");
  core::Trajectory t = testing::MakeTrajectory(3);
  t.Add(10.0, core::Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(std::nan(""), 0.0, 0.0)));
  EXPECT_THROW(WriteTumTrajectory(dir / "t.txt", t), std::runtime_error);
  std::ifstream in(dir / "t.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "kept");
}

TEST(TumTrajectory, AcceptsCommentsCommasTabsAndSortsLines) {
  TempDir dir;
  WriteText(dir / "t.txt",
            "# comment\n\n2.0,1,2,3,0,0,0,1\n1.0\t0 0 0 0 0 0 2\r\n   # indented comment\n");
  const auto t = ReadTumTrajectory(dir / "t.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].stamp, 1.0);
  EXPECT_NEAR(t[0].pose.rotation().w(), 1.0, 1e-12);  // normalised
  EXPECT_EQ(t[1].pose.translation().z(), 3.0);
}

TEST(TumTrajectory, EmptyFileIsEmptyTrajectory) {
  TempDir dir;
  WriteText(dir / "t.txt", "");
  EXPECT_TRUE(ReadTumTrajectory(dir / "t.txt").empty());
}

void ExpectError(const std::string& text, const std::string& where, const std::string& what) {
  TempDir dir;
  WriteText(dir / "bad.txt", text);
  testing::ExpectErrorContaining<DataError>([&] { ReadTumTrajectory(dir / "bad.txt"); },
                                            "bad.txt:" + where + ":");
  testing::ExpectErrorContaining<DataError>([&] { ReadTumTrajectory(dir / "bad.txt"); }, what);
}

TEST(TumTrajectory, BadInputNamesFileAndLine) {
  ExpectError("1 0 0 0 0 0 0 1\n2 0 0 0 0 0", "2", "expected 8 fields");  // truncated
  ExpectError("1 0 0 0 0 0 0 1 9\n", "1", "expected 8 fields");           // extra column
  ExpectError("# c\nhello world 0 0 0 0 0 1\n", "2", "not a number");     // garbage
  ExpectError("1 nan 0 0 0 0 0 1\n", "1", "not finite");
  ExpectError("1 0 0 0 0 0 0 0\n", "1", "zero quaternion");
  ExpectError("1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "2", "repeats");
  ExpectError("1 0 0 0 0 0 0 1\n\x01\x02\0garbage"s, "2", "binary");
}

TEST(TumTrajectory, MissingFileIsADataError) {
  EXPECT_THROW(ReadTumTrajectory("/nonexistent/t.txt"), DataError);
}

TEST(Keyframes, RoundTripAndBadInput) {
  TempDir dir;
  WriteKeyframes(dir / "k.txt", {{0, 1.5}, {4, 2.25}, {9, 3.0}});
  const auto k = ReadKeyframes(dir / "k.txt");
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[1].frame, 4u);
  EXPECT_DOUBLE_EQ(k[2].stamp, 3.0);
  WriteText(dir / "bad.txt", "0 1.0\n0 2.0\n");
  EXPECT_THROW(ReadKeyframes(dir / "bad.txt"), DataError);
  WriteText(dir / "bad.txt", "-1 1.0\n");
  EXPECT_THROW(ReadKeyframes(dir / "bad.txt"), DataError);
}

TEST(Relations, RoundTrip) {
  TempDir dir;
  const core::Pose3 T(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized())),
      Eigen::Vector3d(1, 2, 3));
  WriteRelations(dir / "r.txt", {{1.0, 2.0, T}});
  const auto r = ReadRelations(dir / "r.txt");
  ASSERT_EQ(r.size(), 1u);
  testing::ExpectPoseNear(r[0].T_1_2, T, 1e-8, 1e-8);
  WriteText(dir / "bad.txt", "1 2 3\n");
  EXPECT_THROW(ReadRelations(dir / "bad.txt"), DataError);
}

TEST(TumTrajectory, ReadsRealGroundTruth) {
  HEADWAY_REQUIRE_DATA(gt, "tum/rgbd_dataset_freiburg1_desk_excerpt9/groundtruth.txt");
  const auto t = ReadTumTrajectory(gt);
  EXPECT_EQ(t.size(), 2335u);
  EXPECT_TRUE(t.IsSorted());
}

}  // namespace
}  // namespace headway::io
