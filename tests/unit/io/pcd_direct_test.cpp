// The PCD files Headway writes (lib/io/src/pcd_direct.hpp) against PCL's own reader, and its
// reader against a file PCL 1.13 wrote (data/pcl_written.pcd: 40 points, sensor origin
// (1.5, -2, 0.25), orientation (w x y z) (0.5, 0.5, -0.5, 0.5)).
#include "pcd_direct.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "headway/io/cloud_io.hpp"
#include "headway/io/error.hpp"
#include "headway/pointcloud/pcl_ops.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

namespace fs = std::filesystem;

std::string Bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void ExpectSame(const ColorCloud& a, const ColorCloud& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_EQ(a.is_dense, b.is_dense) << what;
  EXPECT_EQ(a.sensor_origin_, b.sensor_origin_) << what;
  EXPECT_EQ(a.sensor_orientation_.coeffs(), b.sensor_orientation_.coeffs()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Bits, so that NaN equals NaN.
    for (int c = 0; c < 3; ++c) {
      std::uint32_t u, v;
      std::memcpy(&u, &a[i].data[c], 4);
      std::memcpy(&v, &b[i].data[c], 4);
      ASSERT_EQ(u, v) << what << " point " << i << " coordinate " << c;
    }
    ASSERT_EQ(a[i].rgba, b[i].rgba) << what << " point " << i;
  }
}

ColorCloud Scatter(unsigned seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> metres(0.0f, 20.0f);
  std::uniform_int_distribution<std::uint32_t> colour;
  ColorCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZRGB p;
    p.x = metres(rng);
    p.y = metres(rng);
    p.z = 0.01f * static_cast<float>(i % 300);  // runs LZF compresses
    p.rgba = colour(rng);
    cloud.push_back(p);
  }
  return cloud;
}

// What Headway writes, PCL reads back to the bit; and Headway's reader reads it the same.
TEST(PcdDirect, PclReadsWhatHeadwayWrites) {
  const testing::TempDir dir;
  for (const unsigned seed : {1u, 2u}) {
    ColorCloud cloud = Scatter(seed, seed == 1 ? 50000 : 7);
    if (seed == 2) {
      cloud.points[3].y = std::numeric_limits<float>::quiet_NaN();
      cloud.is_dense = false;
      cloud.sensor_origin_ = Eigen::Vector4f(1.5f, -2.0f, 0.25f, 0.0f);
      cloud.sensor_orientation_ = Eigen::Quaternionf(0.5f, 0.5f, -0.5f, 0.5f);
    }
    const fs::path file = dir.path() / ("c" + std::to_string(seed) + ".pcd");
    WritePointCloudPcd(file, cloud);
    const auto pcl = pointcloud::ReadPcd(file.string());
    ASSERT_EQ(pcl.status, pointcloud::PcdStatus::kOk) << seed;
    ExpectSame(pcl.cloud, cloud, "PCL's reader");
    const auto own = internal::DecodeOwnPcd(Bytes(file));
    ASSERT_TRUE(own.has_value()) << seed;
    ExpectSame(*own, pcl.cloud, "Headway's reader");
    ExpectSame(ReadPointCloudPcd(file), pcl.cloud, "ReadPointCloudPcd");
  }
}

TEST(PcdDirect, ReadsWhatPclWrote) {
  const fs::path file = fs::path(HEADWAY_SOURCE_DIR) / "tests/unit/io/data/pcl_written.pcd";
  const auto own = internal::DecodeOwnPcd(Bytes(file));
  ASSERT_TRUE(own.has_value());
  const auto pcl = pointcloud::ReadPcd(file.string());
  ASSERT_EQ(pcl.status, pointcloud::PcdStatus::kOk);
  ExpectSame(*own, pcl.cloud, "PCL's file");
  ASSERT_EQ(own->size(), 40u);
  EXPECT_EQ((*own)[39].x, 0.25f * 39 - 3.0f);
  EXPECT_EQ((*own)[39].b, (39 * 37) % 256);
  EXPECT_EQ(own->sensor_origin_, Eigen::Vector4f(1.5f, -2.0f, 0.25f, 0.0f));
  // Headway writes the same header, byte for byte (the LZF block differs: liblzf's larger hash
  // table finds more repeats than PCL's copy of it).
  const std::string ours = internal::EncodePcdBinaryCompressed(*own);
  const std::string theirs = Bytes(file);
  const std::size_t header = theirs.find("DATA binary_compressed\n") + 23;
  EXPECT_EQ(ours.substr(0, header), theirs.substr(0, header));
}

// Anything but the exact layout goes to PCL: other fields or types, other data encodings, a
// truncated block, sizes that disagree, bytes after the block.
TEST(PcdDirect, LeavesEveryOtherFileToPcl) {
  const std::string good = internal::EncodePcdBinaryCompressed(Scatter(3, 2000));
  ASSERT_TRUE(internal::DecodeOwnPcd(good).has_value());
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::size_t data = good.find("DATA binary_compressed\n") + 23;
  std::string sizes = good;
  sizes[data + 4] = static_cast<char>(sizes[data + 4] + 1);
  for (const std::string& bad :
       {replaced("FIELDS x y z rgb", "FIELDS x y z rgba"), replaced("TYPE F F F U", "TYPE F F F F"),
        replaced("SIZE 4 4 4 4", "SIZE 4 4 4 8"), replaced("COUNT 1 1 1 1", "COUNT 1 1 1 2"),
        replaced("POINTS 2000", "POINTS 1999"), replaced("WIDTH 2000", "WIDTH 1000"),
        replaced("VERSION 0.7", "VERSION .7"), replaced("DATA binary_compressed", "DATA binary"),
        replaced("VIEWPOINT 0 0 0", "VIEWPOINT 0 0"), good.substr(0, data - 1),
        good.substr(0, data + 6), good.substr(0, good.size() - 1), good + "x", sizes,
        std::string()}) {
    EXPECT_FALSE(internal::DecodeOwnPcd(bad).has_value()) << bad.substr(0, 300);
  }
}

// What PCL's reader may be handed: every PCD PCL itself writes (binary compressed, binary,
// ascii) and Headway's empty cloud; never a file PCL 1.13 crashes on or one whose header does not
// add up.
TEST(PcdDirect, HandsPclOnlyPlausibleFiles) {
  const std::string good = internal::EncodePcdBinaryCompressed(Scatter(4, 100));
  EXPECT_TRUE(internal::PlausiblePcd(good));
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
      "TYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";
  EXPECT_TRUE(internal::PlausiblePcd(header + "DATA ascii\n1 2 3\n4 5 6\n"));
  EXPECT_TRUE(internal::PlausiblePcd(header + "DATA binary\n" + std::string(24, '\0')));
  EXPECT_FALSE(internal::PlausiblePcd(header + "DATA binary\n" + std::string(23, '\0')));
  EXPECT_TRUE(internal::PlausiblePcd(  // v0.5: COLUMNS, no COUNT, no HEIGHT
      "COLUMNS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n"));
  const testing::TempDir dir;
  WritePointCloudPcd(dir.path() / "empty.pcd", ColorCloud());
  EXPECT_TRUE(internal::PlausiblePcd(Bytes(dir.path() / "empty.pcd")));
  for (const std::string& bad :
       {std::string("garbage\n"), std::string(), header, header + "DATA\n", header + "DATA lzma\n",
        header + "DATA binary_compressed\n1234",
        std::string("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n"),
        std::string("FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n"),
        std::string("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nPOINTS 1\nDATA ascii\n"),
        std::string("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 1\nDATA ascii\n"),
        std::string(
            "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n")}) {
    EXPECT_FALSE(internal::PlausiblePcd(bad)) << bad;
  }
  // Through the reader: one line naming the file, no crash.
  std::ofstream(dir.path() / "garbage.pcd") << "garbage\n";
  testing::ExpectErrorContaining<DataError>([&] { ReadPointCloudPcd(dir.path() / "garbage.pcd"); },
                                            "not a readable PCD");
}

}  // namespace
}  // namespace headway::io
