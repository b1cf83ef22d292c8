#include "headway/odometry/rgbd_odometry.hpp"

#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <stdexcept>

#include "depth_maps.hpp"
#include "feature_pairs.hpp"
#include "headway/core/options.hpp"
#include "icp.hpp"
#include "keyframe_window.hpp"
#include "pair_registrar.hpp"
#include "ransac.hpp"

namespace headway::odometry {
using internal::Clock;
using internal::Since;

bool OdometryOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (ransac.max_iterations < 1) return fail("odometry.ransac.max_iterations >= 1");
  if (!(ransac.confidence > 0 && ransac.confidence < 1)) {
    return fail("odometry.ransac.confidence in (0, 1)");
  }
  if (!(ransac.threshold > 0 && ransac.threshold_per_m2 >= 0)) {
    return fail("odometry.ransac thresholds must be positive");
  }
  if (ransac.min_inliers < 3) return fail("odometry.ransac.min_inliers >= 3");
  if (icp.iterations < 1 || !(icp.voxel > 0) || !(icp.min_distance > 0) ||
      icp.max_distance < icp.min_distance || !(icp.huber > 0) || icp.min_correspondences < 6 ||
      !(icp.max_depth > 0)) {
    return fail(
        "odometry.icp: iterations >= 1, voxel > 0, 0 < min_distance <= max_distance, "
        "huber > 0, min_correspondences >= 6, max_depth > 0");
  }
  if (!keyframe_match.IsValid(why)) return false;
  if (!(keyframes.threshold > 0) || keyframes.weight_translation < 0 ||
      keyframes.weight_rotation < 0 || !(keyframes.max_angle >= 0) ||
      !(keyframes.min_shared >= 0 && keyframes.min_shared < 1)) {
    return fail(
        "odometry.keyframes: threshold > 0, weights >= 0, max_angle >= 0, 0 <= min_shared < 1");
  }
  if (window.keyframes < 0 || !(window.gate > 0) || window.iterations < 1) {
    return fail("odometry.window: keyframes >= 0, gate > 0, iterations >= 1");
  }
  return true;
}

OdometryResult RunOdometry(const core::RgbdFrames& source, const core::CameraConfig& camera,
                           const std::vector<core::FrameFeatures>& frames,
                           const std::vector<core::FrameMatches>& matches, const OdometryOptions& o,
                           const core::ProgressFn& progress) {
  core::RequireValid(o);
  const std::size_t n = source.size();
  if (frames.size() != n) {
    throw std::invalid_argument("the features hold " + std::to_string(frames.size()) +
                                " frames, the sequence " + std::to_string(n) +
                                ": run extract again");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (frames[i].frame != i) throw std::invalid_argument("features out of frame order");
  }
  const auto start = Clock::now();
  OdometryResult result;
  result.status.resize(n);
  internal::PairRegistrar registrar(source, camera.intrinsics, frames, matches, o, &result.times);
  // Depth maps are prepared ahead on other threads while frames are registered.
  constexpr std::size_t kAhead = 3;
  for (std::size_t i = 0; i < std::min(n, kAhead); ++i) registrar.Prefetch(i);
  auto register_pair = [&](std::size_t ref, std::size_t cur, const core::Pose3& guess,
                           bool depth = true) {
    return registrar.Register(ref, cur, guess, depth);
  };

  std::vector<core::Pose3> T_c0(n);   // camera k in camera 0's frame
  std::vector<core::Pose3> T_ref(n);  // camera k in its reference's frame (as registered)
  internal::KeyframeWindow window(o.window);
  std::vector<core::Matrix6d> cov_since_kf(n, core::Matrix6d::Zero());
  std::size_t kf = 0;
  int kf_inliers = 0;  // RANSAC inliers of the frame after the keyframe, against it
  // A frame's depth stays loaded while it is the keyframe, or while the window registers it
  // again with ICP.
  auto release = [&](std::size_t i) {
    if (i != kf && !(o.window.icp && window.Holds(i))) registrar.Release(i);
  };
  result.keyframes.push_back({0, source.Stamp(0)});
  result.status[0].reference = 0;
  core::Pose3 velocity;  // last frame-to-frame motion
  for (std::size_t k = 1; k < n; ++k) {
    registrar.Prefetch(k + kAhead - 1);
    const core::Pose3 predicted = T_c0[k - 1] * velocity;
    internal::Registration reg;
    if (o.keyframe_tracking && kf + 1 < k) {
      reg = register_pair(kf, k, T_c0[kf].Inverse() * predicted);
      if (reg.status.inliers < o.ransac.min_inliers) reg.ok = false;  // features must agree
    }
    if (!reg.ok) reg = register_pair(k - 1, k, velocity);
    if (!reg.ok) {
      reg.status.lost = true;
      reg.T_ref_cur = T_c0[reg.status.reference].Inverse() * predicted;
      reg.covariance = internal::WeakCovariance();
      ++result.lost_frames;
    }
    const std::size_t ref = reg.status.reference;
    T_ref[k] = reg.T_ref_cur;
    T_c0[k] = T_c0[ref] * reg.T_ref_cur;
    // The registration's covariance is of exp(d) T_ref_cur, in the reference frame; chained from
    // a frame after the keyframe it is carried into the keyframe's frame by Ad(T_kf_ref).
    if (ref == kf) {
      cov_since_kf[k] = reg.covariance;
    } else {
      const core::Matrix6d A = (T_c0[kf].Inverse() * T_c0[ref]).Adjoint();
      cov_since_kf[k] = cov_since_kf[ref] + A * reg.covariance * A.transpose();
    }
    result.status[k] = reg.status;
    if (progress) progress(k + 1, n);
    velocity = T_c0[k - 1].Inverse() * T_c0[k];
    // Release depth maps no longer needed (neither the keyframe nor the previous frame).
    if (k >= 2) release(k - 2);

    const core::Pose3 since = T_c0[kf].Inverse() * T_c0[k];
    const double index = o.keyframes.weight_translation * since.translation().norm() +
                         o.keyframes.weight_rotation * since.Angle();
    const bool turned =
        o.keyframes.max_angle > 0 && since.Angle() >= o.keyframes.max_angle * M_PI / 180.0;
    if (k == kf + 1) kf_inliers = reg.status.reference == kf ? reg.status.inliers : 0;
    const bool moved_on =
        o.keyframes.min_shared > 0 && kf_inliers > 0 &&
        (reg.status.reference != kf || reg.status.inliers < o.keyframes.min_shared * kf_inliers);
    if (index >= o.keyframes.threshold || turned || moved_on) {
      core::Edge3 e;
      e.from = static_cast<int>(kf);
      e.to = static_cast<int>(k);
      e.T_from_to = since;
      // The registrations' covariance is of exp(d) T (their refinement's perturbation); the
      // pose graph's residual perturbs T on the right.
      e.information = core::RightPerturbationInformation(since, cov_since_kf[k].inverse());
      result.graph.edges.push_back(e);
      const std::size_t previous = kf;
      kf = k;
      if (window.enabled()) {
        const auto t0 = Clock::now();
        const std::vector<std::size_t> dropped = window.Add(e, e.information.inverse());
        // The partners' registrations, the first here and the others on threads of their own
        // when they use the features alone (PairRegistrar::Register); kept in partner order.
        const std::vector<std::size_t> partners = window.Partners();
        std::vector<internal::Registration> registered(partners.size());
        std::vector<StageTimes> partner_times(partners.size());
        auto register_partner = [&](std::size_t i) {
          const std::size_t j = partners[i];
          registered[i] = registrar.Register(j, k, T_c0[j].Inverse() * T_c0[k], o.window.icp,
                                             &partner_times[i]);
        };
        std::vector<std::future<void>> running;
        for (std::size_t i = 1; i < partners.size() && !o.window.icp; ++i) {
          running.push_back(std::async(std::launch::async, register_partner, i));
        }
        for (std::size_t i = 0; i < partners.size(); ++i) {
          if (i == 0 || o.window.icp) register_partner(i);
        }
        for (auto& r : running) r.get();
        for (const StageTimes& t : partner_times) {
          result.times.depth += t.depth;
          result.times.match += t.match;
          result.times.ransac += t.ransac;
          result.times.icp += t.icp;
        }
        for (std::size_t i = 0; i < partners.size(); ++i) {
          const std::size_t j = partners[i];
          const internal::Registration& w = registered[i];
          ++result.window_pairs;
          if (!w.ok || w.status.inliers < o.ransac.min_inliers) continue;
          core::Edge3 extra;
          extra.from = static_cast<int>(j);
          extra.to = static_cast<int>(k);
          extra.T_from_to = w.T_ref_cur;
          extra.information =
              core::RightPerturbationInformation(w.T_ref_cur, w.covariance.inverse());
          if (window.Offer(extra, extra.information.inverse(), T_c0)) ++result.window_edges;
        }
        window.Refine(&T_c0);
        result.times.window += Since(t0);
        for (const std::size_t i : dropped) release(i);
      }
      if (previous + 1 < k) release(previous);
      cov_since_kf[k].setZero();
      result.keyframes.push_back({k, source.Stamp(k)});
    }
  }
  result.window_variance_factor = window.VarianceFactor();
  if (window.enabled()) {
    // Every frame but a keyframe follows its reference's refined pose, in frame order; the
    // keyframes' edges carry the refined relative poses.
    std::vector<bool> is_keyframe(n, false);
    for (const auto& kfe : result.keyframes) is_keyframe[kfe.frame] = true;
    for (std::size_t k = 1; k < n; ++k) {
      if (!is_keyframe[k]) T_c0[k] = T_c0[result.status[k].reference] * T_ref[k];
    }
    for (core::Edge3& e : result.graph.edges) {
      e.T_from_to =
          T_c0[static_cast<std::size_t>(e.from)].Inverse() * T_c0[static_cast<std::size_t>(e.to)];
    }
  }
  const core::Pose3& T_body_camera = camera.mounting.T_body_camera;
  for (std::size_t k = 0; k < n; ++k) {
    result.trajectory.Add(source.Stamp(k), T_body_camera * T_c0[k]);
  }
  for (const auto& kfe : result.keyframes) {
    result.graph.vertices[static_cast<int>(kfe.frame)] = T_body_camera * T_c0[kfe.frame];
  }
  result.graph.fixed.insert(0);
  result.times.total = Since(start);
  return result;
}

PairRegistration RegisterFramePair(const core::RgbdFrames& source,
                                   const core::CameraIntrinsics& camera,
                                   const core::FrameFeatures& a, const core::FrameFeatures& b,
                                   const core::FrameMatches& m, const RegistrationOptions& o) {
  PairRegistration out;
  const double focal = internal::ColorFocal(camera);
  const internal::FeaturePairs all =
      internal::LiftMatches(a, b, m, o.icp.feature_pixel_sigma, focal);
  const auto ransac = internal::EstimateRigidRansac(all.ref, all.cur, o.ransac, focal,
                                                    o.seed * 7919ULL + a.frame * 31ULL + b.frame);
  if (!ransac.ok) return out;
  const internal::FeaturePairs pairs = internal::Subset(all, ransac.inliers);
  internal::IcpResult refined;
  if (o.icp.enabled && a.frame < source.size() && b.frame < source.size()) {
    const internal::DepthLoader loader(camera, o.icp.voxel, o.icp.max_depth, o.icp.depth_noise);
    const auto ma = loader.Build(source.Depth(a.frame));
    const auto mb = loader.Build(source.Depth(b.frame));
    refined = internal::RefineIcp(&ma, &mb, ransac.T_ref_cur, pairs, o.icp);
  }
  if (!refined.ok) refined = internal::RefineIcp(nullptr, nullptr, ransac.T_ref_cur, pairs, o.icp);
  out.ok = true;
  out.inliers = static_cast<int>(ransac.inliers.size());
  out.T_a_b = refined.ok ? refined.T_ref_cur : ransac.T_ref_cur;
  out.information = core::RightPerturbationInformation(
      out.T_a_b,
      refined.ok ? refined.information : internal::FeatureCovariance(out.inliers).inverse());
  return out;
}

}  // namespace headway::odometry
