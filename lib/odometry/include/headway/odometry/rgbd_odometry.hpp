#pragma once
// `headway odometry`: the paper's positioning front end. Per frame pair: RANSAC over 3D-3D
// feature matches (3-point samples, depth-dependent inlier threshold, adaptive iterations,
// seeded), Kabsch on all inliers, then point-to-plane ICP on the depth clouds initialised by it.
// Keyframes by the motion index w_t * |t| + w_r * angle; a pose graph of keyframes.

#include <cstdint>
#include <string>
#include <vector>

#include "headway/core/features.hpp"
#include "headway/core/frames.hpp"
#include "headway/core/pose_graph.hpp"
#include "headway/core/progress.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/core/trajectory.hpp"
#include "headway/features/match.hpp"

namespace headway::odometry {

struct RansacOptions {
  // Draws at most; fewer once `confidence` that one 3-point sample was all inliers is reached.
  // 300 reach 99.9 % down to an inlier share of 29 % (log(0.001) / log(1 - 0.29^3) = 280).
  int max_iterations = 300;
  double confidence = 0.999;
  // Metres at zero depth (a keypoint's pixel and the depth interpolated under it) plus this times
  // depth^2: three standard deviations of the Kinect's depth noise, 1.4e-3 z^2.
  double threshold = 0.015;
  double threshold_per_m2 = 0.004;
  // Pixels in the reference image: three standard deviations of a keypoint's position (1 px).
  double reprojection_threshold = 3.0;
  // Inliers below which a pair is not registered by features (the frame then tries its
  // predecessor, then depth alone from the constant-velocity guess).
  int min_inliers = 15;
};

struct IcpOptions {
  bool enabled = true;
  int iterations = 15;
  double voxel = 0.025;  // source cloud voxel size, metres
  // Correspondence distance, metres, in the first iteration (RANSAC's start is within a few
  // centimetres), shrinking to min_distance in the last: three standard deviations of the depth
  // noise at 2.2 m (widened with depth by depth_noise).
  double max_distance = 0.08;
  double min_distance = 0.02;
  double max_normal_angle = 30.0;  // degrees between a point's and its match's normals
  double huber = 2.0;              // Huber threshold, in units of the residual's noise sigma
  double depth_noise = 1.4e-3;     // sigma = depth_noise * z^2, widens the gates with depth
  int min_correspondences = 300;
  double effective_points = 50.0;    // the depth cloud weighs as much as this many points
  double feature_pixel_sigma = 1.0;  // keypoint position noise, pixels
  double max_depth = 4.0;            // metres; farther the depth noise passes 2.2 cm (1.4e-3 z^2)
};

struct KeyframeOptions {
  double weight_translation = 1.0;  // per metre
  double weight_rotation = 3.0;     // per radian: 0.1 is 10 cm or 1.9 degrees
  double threshold = 0.1;           // motion index that makes a new keyframe
  // Degrees: a turn this large makes a new keyframe whatever the index (0 = off). Registering
  // across a turn is less precise than across the same index of travel (a hand-held camera):
  // on 7-Scenes 0-599 it takes the ATE from 3.5 to 2.4 cm. On a hand-held sweep (1.7 degrees a
  // frame) nearly every frame becomes a keyframe, as with the index alone, at no cost in
  // accuracy there, only in time (docs/odometry.md, "A hand-held sweep, simulated").
  double max_angle = 0.6;
  // Share of the keyframe's view still seen (0 = off): a frame whose RANSAC inliers against the
  // keyframe fall below this share of the inliers the keyframe's next frame had makes a new
  // keyframe (ORB-SLAM's covisibility idea: a keyframe when the view has moved on). Off by
  // default: with or in place of the turn rule, 0.7-0.95 cost ATE on 7-Scenes or on the
  // roadheader's slow motion (where 5 % fewer inliers is noise), and on the sweep no share did
  // better than the turn rule after loop closure (docs/odometry.md).
  double min_shared = 0.0;
};

// Sliding-window refinement (0 keyframes = off): each new keyframe is also registered against
// up to `keyframes` earlier keyframes besides its predecessor, and the window's poses are
// optimised on the paper's pose-graph terms, the oldest fixed. The odometry's graph then carries
// the refined relative poses on its edges (loopclose and optimize start from them).
struct WindowOptions {
  int keyframes = 2;
  // Register the extra pairs with the depth (ICP) as well as the features: about 10 ms a pair at
  // 640x480 on this machine, against about 2 ms for the features alone.
  bool icp = false;
  // Chi-square, 6 degrees of freedom, 99.9 %: an extra edge's difference from the chain, on the
  // sum of both covariances, above this is refused (one good edge in a thousand).
  double gate = 22.46;
  // Levenberg-Marquardt iterations per window, at most. The window starts at the chain, a few
  // millimetres from its optimum: 3, 10 and 50 gave the same ATE to the micrometre (sim `small`,
  // 7-Scenes 0-299).
  int iterations = 10;
};

// What registering two arbitrary frames needs (loop verification): the odometry's RANSAC, ICP
// and seed.
struct RegistrationOptions {
  RansacOptions ransac;
  IcpOptions icp;
  std::uint64_t seed = 1;
};

struct OdometryOptions {
  RansacOptions ransac;
  IcpOptions icp;
  KeyframeOptions keyframes;
  WindowOptions window;
  // Register each frame against the latest keyframe when that has at least ransac.min_inliers
  // RANSAC inliers, else against the previous frame: drift then grows per keyframe, not per
  // frame. The pair's matches come from matches.hwm when its window holds them, else they are
  // made here with `keyframe_match` (the same brute-force matcher as `headway match`).
  bool keyframe_tracking = true;
  features::MatchOptions keyframe_match;
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
  RegistrationOptions Registration() const { return {ransac, icp, seed}; }
};

struct FrameStatus {
  std::size_t reference = 0;  // frame it was registered against
  int matches = 0;            // 3D-3D feature matches with the reference
  int inliers = 0;            // RANSAC inliers (0 when RANSAC failed)
  int icp_points = 0;         // ICP correspondences in the last iteration
  double icp_rms = 0.0;       // ICP residual in units of the depth noise model
  bool lost = false;          // neither features nor ICP could register it
};

struct StageTimes {
  double depth = 0.0, match = 0.0, ransac = 0.0, icp = 0.0, window = 0.0, total = 0.0;  // s
};

struct OdometryResult {
  core::Trajectory trajectory;  // T_map_camera of every frame
  std::vector<core::KeyframeEntry> keyframes;
  core::PoseGraph3 graph;           // keyframe vertices (T_map_camera), odometry edges
  std::vector<FrameStatus> status;  // per frame (frame 0: reference 0, not lost)
  std::size_t lost_frames = 0;
  std::size_t window_pairs = 0;         // extra keyframe pairs registered for the window
  std::size_t window_edges = 0;         // of them, kept by the gate
  double window_variance_factor = 1.0;  // their chi-square from the chain per degree of freedom
  StageTimes times;
};

// `frames` and `matches` as `extract` and `match` made them from `source` seen by `camera`.
// Throws core::DataError for an unreadable depth image, std::invalid_argument for inconsistent
// inputs.
OdometryResult RunOdometry(const core::RgbdFrames& source, const core::CameraConfig& camera,
                           const std::vector<core::FrameFeatures>& frames,
                           const std::vector<core::FrameMatches>& matches,
                           const OdometryOptions& options = {},
                           const core::ProgressFn& progress = {});

// Registration of two arbitrary frames (loop verification): RANSAC + weighted Kabsch on the
// matches, then the joint feature/ICP refinement; `ok` needs ransac.min_inliers inliers.
struct PairRegistration {
  bool ok = false;
  core::Pose3 T_a_b;  // frame b's camera in frame a's camera frame
  int inliers = 0;
  // About T_a_b exp(d) (the pose graph residual's perturbation), translation first.
  core::Matrix6d information = core::Matrix6d::Zero();
};
PairRegistration RegisterFramePair(const core::RgbdFrames& source,
                                   const core::CameraIntrinsics& camera,
                                   const core::FrameFeatures& a, const core::FrameFeatures& b,
                                   const core::FrameMatches& matches,
                                   const RegistrationOptions& options);

template <typename Io>
void Fields(Io& io, OdometryOptions& o) {
  io.Section("odometry");
  io.Field("keyframe_tracking", o.keyframe_tracking);
  io.Field("seed", o.seed);
  io.Section("keyframe_match");
  io.Field("min_factor", o.keyframe_match.min_factor);
  io.Field("distance_floor", o.keyframe_match.distance_floor);
  io.Field("cross_check", o.keyframe_match.cross_check);
  io.Field("ratio", o.keyframe_match.ratio);
  io.EndSection();
  io.Section("ransac");
  io.Field("max_iterations", o.ransac.max_iterations);
  io.Field("confidence", o.ransac.confidence);
  io.Field("threshold", o.ransac.threshold);
  io.Field("threshold_per_m2", o.ransac.threshold_per_m2);
  io.Field("reprojection_threshold", o.ransac.reprojection_threshold);
  io.Field("min_inliers", o.ransac.min_inliers);
  io.EndSection();
  io.Section("icp");
  io.Field("enabled", o.icp.enabled);
  io.Field("iterations", o.icp.iterations);
  io.Field("voxel", o.icp.voxel);
  io.Field("max_distance", o.icp.max_distance);
  io.Field("min_distance", o.icp.min_distance);
  io.Field("max_normal_angle", o.icp.max_normal_angle);
  io.Field("huber", o.icp.huber);
  io.Field("depth_noise", o.icp.depth_noise);
  io.Field("min_correspondences", o.icp.min_correspondences);
  io.Field("effective_points", o.icp.effective_points);
  io.Field("feature_pixel_sigma", o.icp.feature_pixel_sigma);
  io.Field("max_depth", o.icp.max_depth);
  io.EndSection();
  io.Section("keyframes");
  io.Field("weight_translation", o.keyframes.weight_translation);
  io.Field("weight_rotation", o.keyframes.weight_rotation);
  io.Field("threshold", o.keyframes.threshold);
  io.Field("max_angle", o.keyframes.max_angle);
  io.Field("min_shared", o.keyframes.min_shared);
  io.EndSection();
  io.Section("window");
  io.Field("keyframes", o.window.keyframes);
  io.Field("icp", o.window.icp);
  io.Field("gate", o.window.gate);
  io.Field("iterations", o.window.iterations);
  io.EndSection();
  io.EndSection();
}

}  // namespace headway::odometry
