#include "headway/io/feature_io.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "headway/io/error.hpp"
#include "headway/io/run_cache.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

using testing::TempDir;

std::vector<core::FrameFeatures> SampleFeatures() {
  std::vector<core::FrameFeatures> frames(3);
  for (std::uint32_t f = 0; f < 3; ++f) {
    frames[f].frame = f * 2;
    frames[f].stamp = 1305031453.359684 + f;
    for (int k = 0; k < 5 * static_cast<int>(f); ++k) {
      core::Keypoint kp;
      kp.u = 10.5f + k;
      kp.v = 20.25f * k;
      kp.octave = k % 8;
      kp.angle = 45.0f * k;
      kp.response = 0.001f * k;
      for (int b = 0; b < 32; ++b) kp.descriptor[b] = static_cast<std::uint8_t>(b * 7 + k);
      kp.point = k % 2 ? Eigen::Vector3f(0.1f, -0.2f, 1.5f) : Eigen::Vector3f::Constant(NAN);
      frames[f].keypoints.push_back(kp);
    }
  }
  return frames;
}

// `run`'s cache serves what the file holds: what it wrote, what it read, and what another
// writer put there since (read again); a missing file is the reader's error.
TEST(RunCache, ServesWhatTheFileHolds) {
  TempDir dir;
  const auto file = dir / "features.hwf";
  RunCache cache(0);
  auto frames = SampleFeatures();
  cache.WriteFeatures(file, frames);
  EXPECT_EQ(ReadFeatures(file).size(), 3u);  // written as WriteFeatures writes
  const auto& held = cache.Features(file);
  ASSERT_EQ(held.size(), 3u);
  EXPECT_EQ(held[2].keypoints[3].u, frames[2].keypoints[3].u);
  // Another writer (a new file renamed over it): read again.
  frames.pop_back();
  WriteFeatures(file, frames);
  EXPECT_EQ(cache.Features(file).size(), 2u);
  // Matches the same way.
  std::vector<core::FrameMatches> pairs(1);
  pairs[0].frame_a = 0;
  pairs[0].frame_b = 2;
  pairs[0].matches.push_back({1, 2, 17});
  cache.WriteMatches(dir / "matches.hwm", pairs);
  EXPECT_EQ(cache.Matches(dir / "matches.hwm").at(0).matches.size(), 1u);
  pairs[0].matches.push_back({3, 4, 5});
  WriteMatches(dir / "matches.hwm", pairs);
  EXPECT_EQ(cache.Matches(dir / "matches.hwm").at(0).matches.size(), 2u);
  cache.DropFeatures();
  EXPECT_EQ(cache.Features(file).size(), 2u);
  EXPECT_THROW(cache.Features(dir / "none.hwf"), DataError);
}

TEST(Features, RoundTrip) {
  TempDir dir;
  const auto frames = SampleFeatures();
  WriteFeatures(dir / "features.hwf", frames);
  const auto back = ReadFeatures(dir / "features.hwf");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].frame, 4u);
  EXPECT_DOUBLE_EQ(back[1].stamp, frames[1].stamp);
  ASSERT_EQ(back[2].keypoints.size(), 10u);
  const auto& a = back[2].keypoints[3];
  const auto& b = frames[2].keypoints[3];
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.octave, b.octave);
  EXPECT_EQ(a.descriptor, b.descriptor);
  EXPECT_EQ(a.point, b.point);
  EXPECT_TRUE(std::isnan(back[2].keypoints[2].point.z()));
}

TEST(Matches, RoundTrip) {
  TempDir dir;
  std::vector<core::FrameMatches> pairs{{0, 1, {{0, 3, 12}, {5, 1, 40}}}, {1, 2, {}}};
  WriteMatches(dir / "matches.hwm", pairs);
  const auto back = ReadMatches(dir / "matches.hwm");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].matches[1].query, 5u);
  EXPECT_EQ(back[0].matches[1].distance, 40u);
  EXPECT_TRUE(back[1].matches.empty());
}

void ExpectError(const std::string& bytes, const std::string& what) {
  TempDir dir;
  testing::WriteText(dir / "f.hwf", bytes);
  testing::ExpectErrorContaining<DataError>([&] { ReadFeatures(dir / "f.hwf"); }, what);
}

TEST(Features, BadInput) {
  TempDir dir;
  WriteFeatures(dir / "good.hwf", SampleFeatures());
  const std::string good = testing::ReadText(dir / "good.hwf");
  ExpectError("", "too short");
  ExpectError(std::string(good).replace(0, 2, "XX"), "bad magic");
  std::string version = good;
  version[8] = 9;
  ExpectError(version, "format version 9");
  ExpectError(good.substr(0, good.size() - 7), "f.hwf:record 2: ");
  ExpectError(good + "x", "trailing bytes");
  std::string huge = good;
  huge[12] = '\xff';  // record count byte
  ExpectError(huge, "exceeds the file size");
  // A matches file is not a features file.
  WriteMatches(dir / "m.hwm", {});
  EXPECT_THROW(ReadFeatures(dir / "m.hwm"), DataError);
  EXPECT_THROW(ReadMatches(dir / "good.hwf"), DataError);
}

}  // namespace
}  // namespace headway::io
