// The colour camera's focal length estimated from the frames (extract's self-calibration).

#include "headway/odometry/color_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "../../../lib/sim/src/render.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/features/extract.hpp"
#include "headway/features/lift.hpp"
#include "headway/features/match.hpp"
#include "headway/io/image_io.hpp"
#include "headway/sim/scene.hpp"
#include "test_helpers.hpp"

namespace headway::odometry {
namespace {

void AddBox(std::vector<sim::Triangle>& t, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
            sim::Material material) {
  const Eigen::Vector3f c[8] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()},
                                {hi.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), lo.z()},
                                {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()},
                                {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 3, 7, 4}};
  for (const auto& f : faces) {
    t.push_back({c[f[0]], c[f[1]], c[f[2]], material});
    t.push_back({c[f[0]], c[f[2]], c[f[3]], material});
  }
}

// A hand-held camera in a furnished room (4 x 4 x 2.8 m, boxes on the floor and against the
// walls): depth fixes every direction of motion, unlike a roadway's axis. 60 frames; the camera
// sways 0.3 m and turns 25 degrees of yaw and 10 of pitch (times `amplitude`). Registered, no
// lens distortion. Rendered into memory.
struct Room {
  core::CameraConfig camera;
  core::RgbdImages frames;
};

Room RenderRoom(double amplitude = 1.0) {
  std::vector<sim::Triangle> t;
  AddBox(t, {-2, -2, -0.1f}, {2, 2, 0}, sim::Material::kFloor);
  AddBox(t, {-2, -2, 2.8f}, {2, 2, 2.9f}, sim::Material::kRoofMesh);
  AddBox(t, {-2.1f, -2, 0}, {-2, 2, 2.8f}, sim::Material::kRock);
  AddBox(t, {2, -2, 0}, {2.1f, 2, 2.8f}, sim::Material::kRock);
  AddBox(t, {-2, 2, 0}, {2, 2.1f, 2.8f}, sim::Material::kRock);
  AddBox(t, {-2, -2.1f, 0}, {2, -2, 2.8f}, sim::Material::kRock);
  AddBox(t, {-1.5f, 1.2f, 0}, {-0.6f, 2, 0.9f}, sim::Material::kPaint);
  AddBox(t, {0.3f, 1.5f, 0}, {1.2f, 2, 1.6f}, sim::Material::kSteel);
  AddBox(t, {1.3f, 0.2f, 0}, {2, 1.0f, 0.7f}, sim::Material::kPaint);
  AddBox(t, {-2, 0.0f, 0.8f}, {-1.6f, 1.1f, 1.3f}, sim::Material::kBelt);
  AddBox(t, {-0.4f, 1.7f, 1.9f}, {0.5f, 2, 2.3f}, sim::Material::kBoltPlate);
  const sim::Scene scene(std::move(t));
  const sim::internal::Texturer texturer(3);
  Room room;
  core::CameraConfig& camera = room.camera;
  camera.intrinsics = core::TumPreset(core::TumCamera::kFreiburg3);
  const auto rays = sim::internal::PixelRays(camera.intrinsics);
  const sim::CameraOptions camera_options;
  sim::LightingOptions light;
  light.ambient = 0.3;
  const sim::internal::RenderContext ctx{scene,          texturer, rays, camera.intrinsics,
                                         camera_options, light};
  sim::internal::VisibilityBuffer visibility(rays, camera.intrinsics.width,
                                             camera.intrinsics.height);
  constexpr int kFrames = 60;
  constexpr double kPi = 3.14159265358979;
  for (int k = 0; k < kFrames; ++k) {
    const double phase = 2 * kPi * k / kFrames;
    const double yaw = amplitude * 25.0 * kPi / 180 * std::sin(phase);
    const double pitch = amplitude * 10.0 * kPi / 180 * std::sin(2 * phase);
    const Eigen::Vector3d forward(std::sin(yaw) * std::cos(pitch), std::cos(yaw) * std::cos(pitch),
                                  std::sin(pitch));
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Matrix3d R;
    R << right, forward.cross(right), forward;  // camera x right, y down, z forward
    const Eigen::Vector3d origin(amplitude * 0.3 * std::sin(phase),
                                 -1.0 + amplitude * 0.15 * std::cos(phase), 1.4);
    const core::Pose3 T_W_camera(Eigen::Quaterniond(R), origin);
    const auto frame = sim::internal::RenderFrame(ctx, visibility, T_W_camera, 11 + k);
    room.frames.Add(
        {1000 + k / 30.0, io::ToColorImage(frame.colour), io::ToDepthImage(frame.depth)});
  }
  return room;
}

// The same frames as an unregistered camera whose depth image has `1 / ratio` times the colour
// focal length (same principal point): depth resampled, nearest reading, into that pinhole.
Room WithNarrowerDepth(const Room& room, double ratio) {
  Room out;
  out.camera = room.camera;
  core::CameraIntrinsics& k = out.camera.intrinsics;
  k.fx /= ratio;
  k.fy /= ratio;
  for (std::size_t i = 0; i < room.frames.size(); ++i) {
    const core::DepthImage d = room.frames.Depth(i);
    core::DepthImage r(d.width, d.height, 0);
    for (int v = 0; v < d.height; ++v) {
      for (int u = 0; u < d.width; ++u) {
        const long su = std::lround(k.cx + ratio * (u - k.cx));
        const long sv = std::lround(k.cy + ratio * (v - k.cy));
        if (su >= 0 && sv >= 0 && su < d.width && sv < d.height) {
          r.Row(v)[u] = d.Row(static_cast<int>(sv))[su];
        }
      }
    }
    out.frames.Add({room.frames.Stamp(i), room.frames.Color(i), std::move(r)});
  }
  return out;
}

// The room, rendered once for the tests of this file.
const Room& TheRoom() {
  static const Room room = RenderRoom();
  return room;
}

TEST(ColorCalibration, FindsAnUnregisteredColourFocalAndKeepsARegisteredOne) {
  const Room& seq = TheRoom();
  ASSERT_EQ(seq.frames.size(), 60u);
  const features::ExtractOptions options;
  const auto registered =
      features::ExtractFeatures(seq.frames, seq.camera.intrinsics, options).frames;

  // Registered depth: the ratio comes out at 1 and one pinhole is kept.
  const ColorFocalEstimate same = EstimateColorFocal(seq.frames, seq.camera.intrinsics, options);
  EXPECT_NEAR(same.ratio, 1.0, 0.01) << same.summary;
  EXPECT_FALSE(same.applied) << same.summary;
  EXPECT_GE(same.pairs, options.color_calibration.min_pairs);

  // Depth with a 1/0.9 times longer focal length, as a Kinect v1's: colour focal 0.9 x depth's.
  Room narrow = WithNarrowerDepth(seq, 0.9);
  const ColorFocalEstimate est =
      EstimateColorFocal(narrow.frames, narrow.camera.intrinsics, options);
  EXPECT_NEAR(est.ratio, 0.9, 0.01) << est.summary;
  EXPECT_TRUE(est.applied) << est.summary;
  EXPECT_LT(est.sigma, options.color_calibration.max_sigma);
  EXPECT_NEAR(est.color.fx, seq.camera.intrinsics.fx, 0.01 * seq.camera.intrinsics.fx);

  // Lifted through the estimate, the keypoints land where registered depth put them.
  narrow.camera.intrinsics.color = est.color;
  const auto frames =
      features::ExtractFeatures(narrow.frames, narrow.camera.intrinsics, options).frames;
  std::vector<double> gaps;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    ASSERT_EQ(frames[f].keypoints.size(), registered[f].keypoints.size());
    for (std::size_t i = 0; i < frames[f].keypoints.size(); ++i) {
      const auto& a = frames[f].keypoints[i].point;
      const auto& b = registered[f].keypoints[i].point;
      if (a.allFinite() && b.allFinite()) gaps.push_back((a - b).norm() / b.z());
    }
  }
  ASSERT_GT(gaps.size(), frames.size() * 300);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  EXPECT_LT(gaps[gaps.size() / 2], 0.01);  // median under 1 % of the depth

  // Without frames to compare there is no estimate, and no error.
  const core::RgbdFrameSubset one(seq.frames, {0});
  const ColorFocalEstimate none = EstimateColorFocal(one, seq.camera.intrinsics, options);
  EXPECT_FALSE(none.applied);
  EXPECT_DOUBLE_EQ(none.ratio, 1.0);
  // Invalid options are an error, not a guess.
  features::ExtractOptions bad = options;
  bad.color_calibration.pairs = 0;
  EXPECT_THROW(EstimateColorFocal(seq.frames, seq.camera.intrinsics, bad), std::invalid_argument);
}

// keyframes.max_angle: a hand-held camera's turn makes keyframes that the motion index alone
// would not; none is more than the limit plus one frame's turn from the one before.
// The room at a fifth of the motion (about half a degree a frame, 0.03 of motion index), with
// its features and matches.
struct SlowRoom {
  Room seq;
  std::vector<core::FrameFeatures> frames;
  std::vector<core::FrameMatches> matches;
};

SlowRoom RenderSlowRoom() {
  SlowRoom r;
  r.seq = RenderRoom(0.2);
  r.frames = features::ExtractFeatures(r.seq.frames, r.seq.camera.intrinsics).frames;
  r.matches = features::MatchSequence(r.frames);
  return r;
}

TEST(Odometry, TurnsMakeKeyframes) {
  const auto [seq, frames, matches] = RenderSlowRoom();
  OdometryOptions index_only;
  index_only.keyframes.max_angle = 0.0;
  const OdometryResult a = RunOdometry(seq.frames, seq.camera, frames, matches, index_only);
  const OdometryResult b = RunOdometry(seq.frames, seq.camera, frames, matches);
  EXPECT_GT(b.keyframes.size(), a.keyframes.size() + 5);
  double step = 0.0;  // largest frame-to-frame turn, radians
  for (std::size_t k = 1; k < b.trajectory.size(); ++k) {
    step = std::max(step, (b.trajectory[k - 1].pose.Inverse() * b.trajectory[k].pose).Angle());
  }
  const double limit = OdometryOptions{}.keyframes.max_angle * M_PI / 180.0 + step;
  for (std::size_t i = 1; i < b.keyframes.size(); ++i) {
    const core::Pose3 since = b.trajectory[b.keyframes[i - 1].frame].pose.Inverse() *
                              b.trajectory[b.keyframes[i].frame].pose;
    EXPECT_LE(since.Angle(), limit) << "keyframe " << b.keyframes[i].frame;
  }
}

// keyframes.min_shared: a new keyframe once the view has moved on. Every frame registered against
// a keyframe (other than the one just after it) shares at least that share of the inliers the
// keyframe's next frame had; a frame that shares less, or could not be registered against the
// keyframe, is itself a keyframe.
TEST(Odometry, CovisibilityMakesKeyframes) {
  const auto [seq, frames, matches] = RenderSlowRoom();
  OdometryOptions o;
  o.keyframes.max_angle = 0.0;
  o.keyframes.threshold = 100.0;  // the motion index never decides
  o.keyframes.min_shared = 0.9;
  const OdometryResult r = RunOdometry(seq.frames, seq.camera, frames, matches, o);
  ASSERT_GT(r.keyframes.size(), 3u);
  std::vector<bool> is_keyframe(seq.frames.size(), false);
  for (const auto& k : r.keyframes) is_keyframe[k.frame] = true;
  std::size_t kf = 0;
  int kf_inliers = 0;
  for (std::size_t k = 1; k < seq.frames.size(); ++k) {
    const FrameStatus& s = r.status[k];
    if (k == kf + 1) kf_inliers = s.inliers;
    const bool shares = s.reference == kf && s.inliers >= 0.9 * kf_inliers;
    EXPECT_EQ(is_keyframe[k], !shares) << "frame " << k;
    if (is_keyframe[k]) kf = k;
  }
  // Without the rule the motion index alone (here never) decides: only frame 0.
  o.keyframes.min_shared = 0.0;
  EXPECT_EQ(RunOdometry(seq.frames, seq.camera, frames, matches, o).keyframes.size(), 1u);
}

// odometry.window.icp: the window's keyframes keep their depth loaded and the extra pairs are
// registered with ICP as well; the same pairs are tried, and the trajectory stays within a
// centimetre of the features-only window's (the room has depth everywhere).
TEST(Odometry, WindowWithIcpRegistersTheSamePairs) {
  const auto [seq, frames, matches] = RenderSlowRoom();
  OdometryOptions features_only;
  OdometryOptions with_icp;
  with_icp.window.icp = true;
  const OdometryResult a = RunOdometry(seq.frames, seq.camera, frames, matches, features_only);
  const OdometryResult b = RunOdometry(seq.frames, seq.camera, frames, matches, with_icp);
  ASSERT_GT(a.window_pairs, 0u);
  EXPECT_EQ(b.window_pairs, a.window_pairs);
  EXPECT_GT(b.window_edges, 0u);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_LT((a.trajectory[k].pose.translation() - b.trajectory[k].pose.translation()).norm(),
              0.01)
        << "frame " << k;
  }
}

}  // namespace
}  // namespace headway::odometry
