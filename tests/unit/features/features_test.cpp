#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "headway/core/error.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/features/extract.hpp"
#include "headway/features/lift.hpp"
#include "headway/features/match.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/sequence_frames.hpp"
#include "test_helpers.hpp"

namespace headway::features {
namespace {

core::Descriptor RandomDescriptor(std::mt19937& rng) {
  core::Descriptor d;
  for (auto& b : d) b = static_cast<std::uint8_t>(rng() & 0xff);
  return d;
}

TEST(Match, MutualBestWithThePapersDistanceFilter) {
  std::mt19937 rng(3);
  core::FrameFeatures a, b;
  a.frame = 0;
  b.frame = 1;
  // 50 keypoints of b are copies of a's with 0..9 flipped bits, in reverse order; 30 more in b
  // are random (distance ~128 to everything).
  for (int i = 0; i < 50; ++i) {
    core::Keypoint k;
    k.descriptor = RandomDescriptor(rng);
    a.keypoints.push_back(k);
  }
  for (int i = 49; i >= 0; --i) {
    core::Keypoint k = a.keypoints[static_cast<std::size_t>(i)];
    for (int f = 0; f < i % 10; ++f) k.descriptor[static_cast<std::size_t>(f)] ^= 1;
    b.keypoints.push_back(k);
  }
  for (int i = 0; i < 30; ++i) {
    core::Keypoint k;
    k.descriptor = RandomDescriptor(rng);
    b.keypoints.push_back(k);
  }
  MatchOptions o;
  const core::FrameMatches m = MatchPair(a, b, o);
  ASSERT_EQ(m.matches.size(), 50u);  // min distance 0: the floor (30 bits) decides
  for (const auto& x : m.matches) {
    EXPECT_EQ(x.train, 49 - x.query);
    EXPECT_EQ(x.distance, x.query % 10);
  }
  o.distance_floor = 0;  // now 2 x min (= 0) rejects all but exact copies
  EXPECT_EQ(MatchPair(a, b, o).matches.size(), 0u);
  o.distance_floor = 5;
  EXPECT_EQ(MatchPair(a, b, o).matches.size(), 25u);  // distances 0..4
  o = MatchOptions();
  o.ratio = 0.8;
  EXPECT_EQ(MatchPair(a, b, o).matches.size(), 50u);
}

TEST(Match, WindowPairsEachFrameWithItsPredecessors) {
  std::vector<core::FrameFeatures> frames(5);
  for (std::uint32_t i = 0; i < 5; ++i) frames[i].frame = i;
  MatchOptions o;
  o.window = 2;
  const auto pairs = MatchSequence(frames, o);
  ASSERT_EQ(pairs.size(), 7u);  // (0,1) (0,2) (1,2) (1,3) (2,3) (2,4) (3,4)
  EXPECT_EQ(pairs[1].frame_a, 0u);
  EXPECT_EQ(pairs[1].frame_b, 2u);
  o.window = 0;
  EXPECT_THROW(MatchSequence(frames, o), std::invalid_argument);
}

// Extraction on frames held in memory: a random texture on a wall 2 m in front of the camera,
// seen in two frames, the second shifted 8 pixels right (the camera moved 2 m * 8 / 525 = 3.05 cm
// left). Every keypoint lifts onto the wall, through the pinhole, and matches move by the shift.
TEST(Extract, InMemoryFramesLiftOntoAKnownWall) {
  core::CameraIntrinsics k;
  k.fx = k.fy = 525.0;
  k.cx = 319.5;
  k.cy = 239.5;
  cv::Mat texture(480, 700, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::RNG rng(11);
  for (int i = 0; i < 600; ++i) {
    const cv::Point c(rng.uniform(0, 700), rng.uniform(0, 480));
    const cv::Scalar colour(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    if (i % 2) {
      cv::circle(texture, c, rng.uniform(3, 20), colour, cv::FILLED);
    } else {
      cv::rectangle(texture, c, c + cv::Point(rng.uniform(4, 30), rng.uniform(4, 30)), colour,
                    cv::FILLED);
    }
  }
  const cv::Mat depth(480, 640, CV_16UC1, cv::Scalar(2 * 5000));  // 2 m at 5000 per metre
  core::RgbdImages frames;
  frames.Add(
      {0.0, io::ToColorImage(texture(cv::Rect(30, 0, 640, 480)).clone()), io::ToDepthImage(depth)});
  frames.Add({0.033, io::ToColorImage(texture(cv::Rect(22, 0, 640, 480)).clone()),
              io::ToDepthImage(depth)});
  const ExtractResult r = ExtractFeatures(frames, k);
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(r.frames[1].stamp, 0.033);
  EXPECT_GT(r.frames[0].keypoints.size(), 500u);
  for (const auto& f : r.frames) {
    for (const auto& kp : f.keypoints) {
      ASSERT_TRUE(std::isfinite(kp.point.z()));
      EXPECT_NEAR(kp.point.z(), 2.0, 1e-3);
      EXPECT_NEAR(kp.point.x(), (kp.u - k.cx) / k.fx * 2.0, 1e-3);
      EXPECT_NEAR(kp.point.y(), (kp.v - k.cy) / k.fy * 2.0, 1e-3);
    }
  }
  const core::FrameMatches m = MatchPair(r.frames[0], r.frames[1], MatchOptions{});
  ASSERT_GT(m.matches.size(), 300u);
  int shifted = 0;
  for (const auto& x : m.matches) {
    const auto& a = r.frames[0].keypoints[x.query];
    const auto& b = r.frames[1].keypoints[x.train];
    // A keypoint is found on its pyramid level's pixel grid, 1.2^octave pixels of the image
    // (and OpenCV rounds each level's size, which scales positions by up to 0.1 % more).
    const double cell = std::pow(1.2, std::max(a.octave, b.octave));
    shifted += std::abs(b.u - a.u - 8.0) <= cell && std::abs(b.v - a.v) <= cell;
  }
  // Measured 651 of 674; the rest pair look-alike shapes (brute force, no motion prior).
  EXPECT_GT(shifted, 0.95 * static_cast<double>(m.matches.size()));
  // A depth image of another size is an error naming the frame.
  core::RgbdImages bad;
  bad.Add({0.0, io::ToColorImage(texture(cv::Rect(0, 0, 640, 480)).clone()),
           core::DepthImage(320, 240)});
  testing::ExpectErrorContaining<core::DataError>(
      [&] { ExtractFeatures(bad, k); }, "frame 0 depth: depth and colour images differ in size");
}

// Frames handed in as already extracted are taken as they are; the rest come out as always.
TEST(Extract, KnownFramesAreKept) {
  HEADWAY_REQUIRE_DATA(root, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  const io::Sequence seq = io::ReadSequence(root);
  const ExtractResult all = ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics);
  core::FrameFeatures marked = all.frames[2];  // recognisable: only its first 10 keypoints
  marked.keypoints.resize(10);
  const ExtractResult some = ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics, {}, {},
                                             {marked, all.frames[5]});
  ASSERT_EQ(some.frames.size(), all.frames.size());
  EXPECT_EQ(some.frames[2].keypoints.size(), 10u);
  for (std::size_t i = 0; i < all.frames.size(); ++i) {
    ASSERT_EQ(some.frames[i].frame, all.frames[i].frame);
    if (i == 2) continue;
    ASSERT_EQ(some.frames[i].keypoints.size(), all.frames[i].keypoints.size());
    for (std::size_t k = 0; k < all.frames[i].keypoints.size(); ++k) {
      EXPECT_EQ(some.frames[i].keypoints[k].descriptor, all.frames[i].keypoints[k].descriptor);
    }
  }
  core::FrameFeatures stray = all.frames[0];
  stray.frame = 99;
  EXPECT_THROW(ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics, {}, {}, {stray}),
               std::invalid_argument);
}

// Features detected with one pinhole and lifted again through a colour pinhole are those
// extracted through it directly, to the bit (fr1's distortion included).
TEST(Extract, ReliftedFeaturesAreThoseExtractedWithTheColourPinhole) {
  HEADWAY_REQUIRE_DATA(root, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  const io::Sequence seq = io::ReadSequence(root);
  const io::SequenceFrames frames(seq);
  core::CameraIntrinsics depth_only = seq.camera.intrinsics;
  depth_only.color.reset();
  ASSERT_TRUE(depth_only.HasDistortion());
  core::CameraIntrinsics with_color = depth_only;
  with_color.color = core::Pinhole{depth_only.fx * 1.04, depth_only.fy * 1.04, depth_only.cx + 3.0,
                                   depth_only.cy - 2.0};
  const ExtractResult first = ExtractFeatures(frames, depth_only, {}, {}, {}, true);
  const ExtractResult direct = ExtractFeatures(frames, with_color);
  ASSERT_EQ(first.detected.size(), first.frames.size());
  auto same = [](float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  std::size_t lifted = 0, moved = 0;
  const std::vector<core::FrameFeatures> relifted =
      Relift(frames, with_color, {}, first.frames, first.detected);
  ASSERT_EQ(relifted.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const core::FrameFeatures& again = relifted[i];
    ASSERT_EQ(again.frame, i);
    ASSERT_EQ(again.keypoints.size(), direct.frames[i].keypoints.size());
    for (std::size_t k = 0; k < again.keypoints.size(); ++k) {
      const core::Keypoint &a = again.keypoints[k], &b = direct.frames[i].keypoints[k];
      ASSERT_EQ(a.descriptor, b.descriptor);
      ASSERT_EQ(a.u, b.u);
      ASSERT_EQ(a.v, b.v);
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(same(a.point[c], b.point[c])) << i << " " << k;
      lifted += std::isfinite(a.point.z());
      moved += a.u != first.frames[i].keypoints[k].u;
    }
  }
  EXPECT_GT(lifted, 4000u);
  EXPECT_GT(moved, 4000u);  // the colour pinhole did move the undistorted keypoints
  EXPECT_THROW(Relift(frames, with_color, {}, first.frames, {}), std::invalid_argument);
  EXPECT_THROW(Relift(frames, with_color, {}, {first.frames[0]}, {{}}), std::invalid_argument);
}

TEST(Extract, RealTumFramesAreBucketedAndLifted) {
  HEADWAY_REQUIRE_DATA(root, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  const io::Sequence seq = io::ReadSequence(root);
  ExtractOptions o;
  o.threads = 2;
  const ExtractResult r = ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics, o);
  ASSERT_EQ(r.frames.size(), 9u);
  for (const auto& f : r.frames) {
    EXPECT_GE(f.keypoints.size(), 900u);
    EXPECT_LE(f.keypoints.size(), 1000u);
    // Spread: every column of the 8 x 6 grid holds keypoints.
    std::vector<int> columns(8, 0);
    for (const auto& k : f.keypoints) {
      ++columns[static_cast<std::size_t>(std::min(7, std::max(0, static_cast<int>(k.u / 80))))];
    }
    for (int c : columns) EXPECT_GT(c, 10);
  }
  EXPECT_GT(static_cast<double>(r.with_depth) / r.keypoints, 0.6);
  // Lifted points project back to their undistorted keypoints.
  const auto& k = seq.camera.intrinsics;
  for (const auto& kp : r.frames[0].keypoints) {
    if (!std::isfinite(kp.point.z())) continue;
    EXPECT_NEAR(k.fx * kp.point.x() / kp.point.z() + k.cx, kp.u, 1e-3);
    EXPECT_NEAR(k.fy * kp.point.y() / kp.point.z() + k.cy, kp.v, 1e-3);
    EXPECT_GT(kp.point.z(), 0.1f);
  }
  // Same output whatever the thread count.
  o.threads = 1;
  const ExtractResult one = ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics, o);
  for (std::size_t i = 0; i < 9; ++i) {
    ASSERT_EQ(one.frames[i].keypoints.size(), r.frames[i].keypoints.size());
    for (std::size_t j = 0; j < one.frames[i].keypoints.size(); ++j) {
      EXPECT_EQ(one.frames[i].keypoints[j].descriptor, r.frames[i].keypoints[j].descriptor);
      EXPECT_EQ(one.frames[i].keypoints[j].u, r.frames[i].keypoints[j].u);
    }
  }
}

// The matcher's own scan must pick exactly what cv::BFMatcher picks (mutual best, ties to the
// lowest index, two best for the ratio test) before the paper's filter.
TEST(Match, SameMatchesAsOpenCvsBruteForceMatcherOnRealFrames) {
  HEADWAY_REQUIRE_DATA(root, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  const io::Sequence seq = io::ReadSequence(root);
  const ExtractResult r = ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics);
  auto descriptors = [](const core::FrameFeatures& f) {
    cv::Mat d(static_cast<int>(f.keypoints.size()), 32, CV_8U);
    for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
      std::copy(f.keypoints[i].descriptor.begin(), f.keypoints[i].descriptor.end(),
                d.ptr<std::uint8_t>(static_cast<int>(i)));
    }
    return d;
  };
  for (double ratio : {0.0, 0.8}) {
    MatchOptions o;
    o.ratio = ratio;
    o.distance_floor = 256;  // keep every mutual match: compare the matcher, not the filter
    for (std::size_t k = 1; k < r.frames.size(); ++k) {
      const auto& fa = r.frames[k - 1];
      const auto& fb = r.frames[k];
      const cv::Mat da = descriptors(fa), db = descriptors(fb);
      std::vector<cv::DMatch> expected;
      cv::BFMatcher bf(cv::NORM_HAMMING, false);
      std::vector<std::vector<cv::DMatch>> ab, ba;
      bf.knnMatch(da, db, ab, 2);
      bf.knnMatch(db, da, ba, 1);
      for (const auto& m : ab) {
        if (m.size() == 2 && ratio > 0 && m[0].distance >= ratio * m[1].distance) continue;
        if (ba[static_cast<std::size_t>(m[0].trainIdx)][0].trainIdx != m[0].queryIdx) continue;
        expected.push_back(m[0]);
      }
      const core::FrameMatches got = MatchPair(fa, fb, o);
      ASSERT_EQ(got.matches.size(), expected.size()) << "pair " << k << " ratio " << ratio;
      EXPECT_GT(got.matches.size(), 300u);
      for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(got.matches[i].query, static_cast<std::uint32_t>(expected[i].queryIdx));
        EXPECT_EQ(got.matches[i].train, static_cast<std::uint32_t>(expected[i].trainIdx));
        EXPECT_EQ(got.matches[i].distance, static_cast<std::uint32_t>(expected[i].distance));
      }
    }
  }
}

TEST(Extract, UnreadableOrWrongTypeImagesAreClearErrors) {
  testing::TempDir dir;
  const auto root = dir / "fr1_bad";
  std::filesystem::create_directories(root / "rgb");
  std::filesystem::create_directories(root / "depth");
  cv::imwrite((root / "rgb/1.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 90, 90)));
  cv::imwrite((root / "depth/1.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(9)));
  testing::WriteText(root / "rgb/2.png", "not a png");
  cv::imwrite((root / "depth/2.png").string(), cv::Mat(48, 64, CV_16UC1, cv::Scalar(9000)));
  testing::WriteText(root / "rgb.txt", "1.0 rgb/1.png\n");
  testing::WriteText(root / "depth.txt", "1.0 depth/1.png\n");
  testing::ExpectErrorContaining<io::DataError>(
      [&] {
        const io::Sequence seq = io::ReadSequence(root);
        ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics);
      },
      "depth must be a 16-bit");
  testing::WriteText(root / "rgb.txt", "2.0 rgb/2.png\n");
  testing::WriteText(root / "depth.txt", "2.0 depth/2.png\n");
  testing::ExpectErrorContaining<io::DataError>(
      [&] {
        const io::Sequence seq = io::ReadSequence(root);
        ExtractFeatures(io::SequenceFrames(seq), seq.camera.intrinsics);
      },
      "rgb/2.png: cannot read the colour image");
}

}  // namespace
}  // namespace headway::features

namespace headway::features {
namespace {

// A keypoint lifted through a colour pinhole equal to the depth pinhole lands where registered
// depth puts it, with lens distortion too (the depth lookup follows the distortion model).
TEST(Lift, ColourPinholeEqualToDepthsMatchesRegisteredLookup) {
  const core::CameraIntrinsics k = core::TumPreset(core::TumCamera::kFreiburg1);  // distorted
  cv::Mat depth(k.height, k.width, CV_16UC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      depth.at<std::uint16_t>(v, u) =
          static_cast<std::uint16_t>(5000 * (1.5 + 0.002 * u + 0.001 * v));
    }
  }
  const ExtractOptions options;
  core::CameraIntrinsics unregistered = k;
  unregistered.color = core::Pinhole{k.fx, k.fy, k.cx, k.cy};
  const KeypointLifter registered_lifter(k, options);
  const KeypointLifter colour_lifter(unregistered, options);
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const std::vector<double> dist(k.distortion.begin(), k.distortion.end());
  const std::vector<cv::Point2f> raw{{40, 30}, {320, 240}, {600, 60}, {500, 420}, {100, 400}};
  std::vector<cv::Point2f> undistorted;
  cv::undistortPoints(raw, undistorted, K, dist, cv::noArray(), K);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const Eigen::Vector3f a =
        registered_lifter.Lift(depth, undistorted[i].x, undistorted[i].y, raw[i]);
    const Eigen::Vector3f b =
        colour_lifter.Lift(depth, undistorted[i].x, undistorted[i].y, {-100, -100});
    ASSERT_TRUE(a.allFinite() && b.allFinite()) << i;
    EXPECT_LT((a - b).norm(), 1e-3f) << i << ": " << a.transpose() << " vs " << b.transpose();
    EXPECT_NEAR(a.z(), 1.5 + 0.002 * raw[i].x + 0.001 * raw[i].y, 1e-3) << i;
  }
}

}  // namespace
}  // namespace headway::features
