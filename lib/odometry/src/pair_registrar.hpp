#pragma once
// Registration of one frame against an earlier one for the odometry: the features' RANSAC motion
// refined with the inlier features and, for the pairs that use it, point-to-plane ICP on the
// depth maps, which are prepared ahead on other threads.

#include <chrono>
#include <cstddef>
#include <future>
#include <map>
#include <utility>
#include <vector>

#include "depth_maps.hpp"
#include "headway/core/features.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::odometry::internal {

using Clock = std::chrono::steady_clock;
inline double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Focal length (pixels) of the colour image the keypoints come from: their pixel noise.
inline double ColorFocal(const core::CameraIntrinsics& k) {
  return k.color ? 0.5 * (k.color->fx + k.color->fy) : 0.5 * (k.fx + k.fy);
}

// Covariance of a registration found by features alone: isotropic, shrinking with inliers.
core::Matrix6d FeatureCovariance(int inliers);
// A lost frame's edge: barely constrains anything.
core::Matrix6d WeakCovariance();

struct Registration {
  bool ok = false;
  core::Pose3 T_ref_cur;
  core::Matrix6d covariance = WeakCovariance();
  FrameStatus status;
};

class PairRegistrar {
 public:
  // Checks that `matches` name frames and keypoints of `frames` (std::invalid_argument
  // otherwise). Every argument must outlive this; `times` collects the time of each step.
  PairRegistrar(const core::RgbdFrames& source, const core::CameraIntrinsics& camera,
                const std::vector<core::FrameFeatures>& frames,
                const std::vector<core::FrameMatches>& matches, const OdometryOptions& options,
                StageTimes* times);

  // Starts preparing frame i's depth maps on another thread (nothing when loaded or i is past
  // the last frame); Release drops them.
  void Prefetch(std::size_t i);
  void Release(std::size_t i) { maps_[i] = {}; }

  // Frame `cur` against `ref`, from `guess` (T_ref_cur) where the features fail. `depth`: refine
  // with ICP on the depth maps, else with the features alone. `times` (optional): where this
  // call's step times go instead of the constructor's. Without depth, calls may run on several
  // threads at once, each with times of its own (they read only the features and matches).
  Registration Register(std::size_t ref, std::size_t cur, const core::Pose3& guess,
                        bool depth = true, StageTimes* times = nullptr);

 private:
  const DepthMaps& Maps(std::size_t i, StageTimes* times);

  const core::RgbdFrames& source_;
  const std::vector<core::FrameFeatures>& frames_;
  const OdometryOptions& o_;
  StageTimes* times_;
  double focal_;
  DepthLoader loader_;
  std::map<std::pair<std::size_t, std::size_t>, const core::FrameMatches*> by_pair_;
  std::vector<std::shared_future<DepthMaps>> maps_;
};

}  // namespace headway::odometry::internal
