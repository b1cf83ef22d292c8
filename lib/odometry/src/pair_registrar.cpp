#include "pair_registrar.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "feature_pairs.hpp"
#include "headway/features/match.hpp"
#include "icp.hpp"
#include "ransac.hpp"

namespace headway::odometry::internal {

// Features alone (no ICP): 1 cm and 0.3 degrees (sigma) with 20 inliers, shrinking as 1/n
// with more; the whitened refinement's own information is used where ICP ran.
core::Matrix6d FeatureCovariance(int inliers) {
  core::Matrix6d c = core::Matrix6d::Zero();
  const double scale = 20.0 / std::max(20, inliers);
  c.diagonal() << 1e-4, 1e-4, 1e-4, 3e-5, 3e-5, 3e-5;
  return c * scale;
}

// A lost frame's constant-velocity guess: 1 m and 18 degrees (sigma), next to nothing.
core::Matrix6d WeakCovariance() {
  core::Matrix6d c = core::Matrix6d::Zero();
  c.diagonal() << 1.0, 1.0, 1.0, 0.1, 0.1, 0.1;
  return c;
}

PairRegistrar::PairRegistrar(const core::RgbdFrames& source, const core::CameraIntrinsics& camera,
                             const std::vector<core::FrameFeatures>& frames,
                             const std::vector<core::FrameMatches>& matches,
                             const OdometryOptions& o, StageTimes* times)
    : source_(source),
      frames_(frames),
      o_(o),
      times_(times),
      focal_(ColorFocal(camera)),
      loader_(camera, o.icp.voxel, o.icp.max_depth, o.icp.depth_noise),
      maps_(frames.size()) {
  const std::size_t n = frames.size();
  for (const auto& m : matches) {
    if (m.frame_a >= n || m.frame_b >= n || m.frame_a >= m.frame_b) {
      throw std::invalid_argument("matches name frames the features do not have");
    }
    for (const auto& x : m.matches) {
      if (x.query >= frames[m.frame_a].keypoints.size() ||
          x.train >= frames[m.frame_b].keypoints.size()) {
        throw std::invalid_argument("a match names a keypoint the features do not have");
      }
    }
    by_pair_[{m.frame_a, m.frame_b}] = &m;
  }
}

void PairRegistrar::Prefetch(std::size_t i) {
  if (i < maps_.size() && !maps_[i].valid()) {
    maps_[i] = std::async(std::launch::async, [this, i] {
                 return loader_.Build(source_.Depth(i));
               }).share();
  }
}

const DepthMaps& PairRegistrar::Maps(std::size_t i, StageTimes* times) {
  const auto t0 = Clock::now();
  const DepthMaps& m = maps_[i].get();
  times->depth += Since(t0);
  return m;
}

Registration PairRegistrar::Register(std::size_t ref, std::size_t cur, const core::Pose3& guess,
                                     bool depth, StageTimes* times) {
  StageTimes* const step_times = times != nullptr ? times : times_;
  Registration r;
  r.status.reference = ref;
  const auto it = by_pair_.find({ref, cur});
  internal::FeaturePairs all;
  if (it != by_pair_.end()) {
    all = internal::LiftMatches(frames_[ref], frames_[cur], *it->second, o_.icp.feature_pixel_sigma,
                                focal_);
  } else if (ref + 1 < cur) {  // a keyframe beyond the match window
    const auto t0 = Clock::now();
    const core::FrameMatches m = features::MatchPair(frames_[ref], frames_[cur], o_.keyframe_match);
    step_times->match += Since(t0);
    all = internal::LiftMatches(frames_[ref], frames_[cur], m, o_.icp.feature_pixel_sigma, focal_);
  }
  r.status.matches = static_cast<int>(all.ref.size());
  auto t0 = Clock::now();
  const internal::RansacResult ransac = internal::EstimateRigidRansac(
      all.ref, all.cur, o_.ransac, focal_, o_.seed * 1000003ULL + cur * 131ULL + ref);
  step_times->ransac += Since(t0);
  core::Pose3 init = guess;
  if (ransac.ok) {
    r.status.inliers = static_cast<int>(ransac.inliers.size());
    init = ransac.T_ref_cur;
    r.ok = true;
    r.T_ref_cur = ransac.T_ref_cur;
    r.covariance = FeatureCovariance(r.status.inliers);
  }
  // Refinement: the inlier features (whitened by their noise) and, with ICP, the depth.
  const internal::FeaturePairs pairs = internal::Subset(all, ransac.inliers);
  const bool use_depth = o_.icp.enabled && depth;
  if ((use_depth && ref + 1 == cur) || ransac.ok) {
    t0 = Clock::now();
    // Without features, the constant-velocity guess holds what the depth leaves free: 2 cm and
    // 1 degree (sigma), generous (2 m/s^2 of a hand-held camera takes it 1 mm off the constant
    // velocity in a 30 Hz frame) so that the depth, where it constrains, decides.
    internal::MotionPrior prior;
    if (!ransac.ok) {
      prior.enabled = true;
      prior.T_ref_cur = guess;
      prior.information.diagonal() << 1.0 / (0.02 * 0.02), 1.0 / (0.02 * 0.02), 1.0 / (0.02 * 0.02),
          1.0 / (0.017 * 0.017), 1.0 / (0.017 * 0.017), 1.0 / (0.017 * 0.017);
    }
    const internal::IcpResult icp =
        use_depth ? internal::RefineIcp(&Maps(ref, step_times), &Maps(cur, step_times), init, pairs,
                                        o_.icp, prior)
                  : internal::RefineIcp(nullptr, nullptr, init, pairs, o_.icp);
    step_times->icp += Since(t0);
    if (icp.ok) {
      // ICP may slide along a corridor's symmetry: it must stay near the features' answer,
      // within 5 cm and 3 degrees (many times the features' own 1 cm and 0.3 degrees).
      const core::Pose3 change = init.Inverse() * icp.T_ref_cur;
      const bool near =
          !ransac.ok || (change.translation().norm() < 0.05 && change.Angle() < 3.0 * M_PI / 180);
      if (near) {
        r.ok = true;
        r.T_ref_cur = icp.T_ref_cur;
        r.status.icp_points = icp.correspondences;
        r.status.icp_rms = icp.rms;
        const Eigen::LDLT<core::Matrix6d> ldlt(icp.information);
        if (ldlt.info() == Eigen::Success && icp.information.determinant() > 0) {
          r.covariance = ldlt.solve(core::Matrix6d::Identity());
        }
      }
    }
  }
  return r;
}

}  // namespace headway::odometry::internal
