// LAS 1.4 and PLY written by io::WriteLas / WritePly, read back by readers written here from the
// specifications (ASPRS LAS 1.4 R15, header fields by their byte offsets; PLY 1.0), not from the
// writer's code.
#include "headway/io/survey_io.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

namespace headway::io {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

template <typename T>
T At(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

std::vector<SurveyPoint> Points(std::size_t n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<SurveyPoint> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Mine-grid-sized coordinates: metres, far from the origin.
    p[i].xyz = Eigen::Vector3d(512345.0 + 30 * u(rng), 4123456.0 + 30 * u(rng), 812.0 + u(rng));
    p[i].r = static_cast<std::uint8_t>(i % 256);
    p[i].g = static_cast<std::uint8_t>((3 * i) % 256);
    p[i].b = 200;
    p[i].time = 1000.0 + 0.1 * static_cast<double>(i);
  }
  return p;
}

TEST(Las, HeaderAndPointsReadBackBySpecification) {
  const fs::path file = fs::temp_directory_path() / "headway_survey_test.las";
  const auto points = Points(1000);
  LasInfo info;
  info.wkt = "LOCAL_CS[\"test\",LOCAL_DATUM[\"test\",0],UNIT[\"metre\",1]]";
  WriteLas(file, points, info);
  const std::string b = ReadAll(file);
  ASSERT_GE(b.size(), 375u);
  EXPECT_EQ(b.substr(0, 4), "LASF");
  EXPECT_EQ(At<std::uint16_t>(b, 6) & 0x10, 0x10);  // WKT bit
  EXPECT_EQ(At<std::uint8_t>(b, 24), 1);
  EXPECT_EQ(At<std::uint8_t>(b, 25), 4);
  EXPECT_EQ(At<std::uint16_t>(b, 94), 375);  // header size
  const auto offset_to_points = At<std::uint32_t>(b, 96);
  EXPECT_EQ(At<std::uint32_t>(b, 100), 1u);  // VLRs
  EXPECT_EQ(At<std::uint8_t>(b, 104), 7);    // point format
  EXPECT_EQ(At<std::uint16_t>(b, 105), 36);  // record length
  EXPECT_EQ(At<std::uint32_t>(b, 107), 0u);  // legacy count, 0 for format 7
  const double sx = At<double>(b, 131), sy = At<double>(b, 139), sz = At<double>(b, 147);
  const double ox = At<double>(b, 155), oy = At<double>(b, 163), oz = At<double>(b, 171);
  const double max_x = At<double>(b, 179), min_x = At<double>(b, 187);
  const double max_y = At<double>(b, 195), min_y = At<double>(b, 203);
  const double max_z = At<double>(b, 211), min_z = At<double>(b, 219);
  EXPECT_EQ(At<std::uint64_t>(b, 247), points.size());  // point count
  EXPECT_EQ(At<std::uint64_t>(b, 255), points.size());  // first returns
  EXPECT_EQ(sx, 0.001);
  EXPECT_EQ(sy, 0.001);
  EXPECT_EQ(sz, 0.001);
  // The WKT VLR right after the header.
  EXPECT_EQ(std::string(b.data() + 375 + 2), "LASF_Projection");
  EXPECT_EQ(At<std::uint16_t>(b, 375 + 18), 2112);
  const auto wkt_length = At<std::uint16_t>(b, 375 + 20);
  EXPECT_EQ(std::string(b.data() + 375 + 54), info.wkt);
  EXPECT_EQ(offset_to_points, 375u + 54u + wkt_length);
  ASSERT_EQ(b.size(), offset_to_points + 36 * points.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t r = offset_to_points + 36 * i;
    const Eigen::Vector3d p(At<std::int32_t>(b, r) * sx + ox, At<std::int32_t>(b, r + 4) * sy + oy,
                            At<std::int32_t>(b, r + 8) * sz + oz);
    EXPECT_LT((p - points[i].xyz).cwiseAbs().maxCoeff(), 0.0005 + 1e-9);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    EXPECT_EQ(At<std::uint8_t>(b, r + 14), 0x11);  // return 1 of 1
    EXPECT_EQ(At<double>(b, r + 22), points[i].time);
    EXPECT_EQ(At<std::uint16_t>(b, r + 30), points[i].r * 257);
    EXPECT_EQ(At<std::uint16_t>(b, r + 32), points[i].g * 257);
    EXPECT_EQ(At<std::uint16_t>(b, r + 34), points[i].b * 257);
  }
  // Bounds: those of the stored points.
  EXPECT_NEAR(min_x, lo.x(), 1e-9);
  EXPECT_NEAR(max_x, hi.x(), 1e-9);
  EXPECT_NEAR(min_y, lo.y(), 1e-9);
  EXPECT_NEAR(max_y, hi.y(), 1e-9);
  EXPECT_NEAR(min_z, lo.z(), 1e-9);
  EXPECT_NEAR(max_z, hi.z(), 1e-9);
  fs::remove(file);
}

TEST(Ply, BinaryWithColoursAndAScalar) {
  const fs::path file = fs::temp_directory_path() / "headway_survey_test.ply";
  const auto points = Points(50);
  std::vector<float> d(points.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = 0.01f * static_cast<float>(i);
  WritePly(file, points, &d, "deviation");
  const std::string b = ReadAll(file);
  const std::size_t end = b.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = b.substr(0, end);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("element vertex 50\n"), std::string::npos);
  EXPECT_NE(header.find("property float deviation"), std::string::npos);
  const std::size_t body = end + 11, record = 3 * 8 + 3 + 4;
  ASSERT_EQ(b.size(), body + record * points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t r = body + record * i;
    EXPECT_EQ(At<double>(b, r), points[i].xyz.x());
    EXPECT_EQ(At<double>(b, r + 16), points[i].xyz.z());
    EXPECT_EQ(At<std::uint8_t>(b, r + 24), points[i].r);
    EXPECT_EQ(At<std::uint8_t>(b, r + 26), points[i].b);
    EXPECT_EQ(At<float>(b, r + 27), d[i]);
  }
  fs::remove(file);
}

}  // namespace
}  // namespace headway::io
