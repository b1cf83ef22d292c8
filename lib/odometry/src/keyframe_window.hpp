#pragma once
// Sliding-window refinement of the newest keyframes: the paper's pose-graph error terms
// e_ij = log(T_ij^-1 T_i^-1 T_j)^v over the last few keyframes. Each new keyframe is registered
// against earlier keyframes of the window besides its predecessor; an edge the chain's own
// uncertainty can explain joins the window's graph, and the window's poses are optimised (Ceres
// Levenberg-Marquardt) with its oldest keyframe fixed. A keyframe that leaves the window keeps
// its pose.

#include <cstddef>
#include <deque>
#include <vector>

#include "headway/core/pose_graph.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::odometry::internal {

class KeyframeWindow {
 public:
  explicit KeyframeWindow(const WindowOptions& options) : options_(options) {}

  bool enabled() const { return options_.keyframes > 0; }
  // True while frame `frame` is a keyframe of the window (its depth may be registered again).
  bool Holds(std::size_t frame) const;
  // Appends keyframe `edge.to` with its odometry edge from its predecessor `edge.from`
  // (covariance `covariance`, translation then rotation), dropping the oldest beyond the window.
  // Returns the keyframes dropped.
  std::vector<std::size_t> Add(const core::Edge3& edge, const core::Matrix6d& covariance);
  // Keyframes to register the newest against, besides its predecessor: newest first.
  std::vector<std::size_t> Partners() const;
  // Offers an edge from a partner to the newest keyframe, measured with covariance `covariance`.
  // Kept when its difference from the chain's estimate (poses `T`, indexed by frame) passes the
  // chi-square gate on the sum of its covariance and the chain's between the two keyframes.
  bool Offer(const core::Edge3& edge, const core::Matrix6d& covariance,
             const std::vector<core::Pose3>& T);
  // Optimises the window's keyframe poses in `T` (indexed by frame), the oldest fixed; nothing
  // to do without an extra edge.
  void Refine(std::vector<core::Pose3>* T) const;
  // Mean squared Mahalanobis distance of the kept extra edges from the chain, per degree of
  // freedom: about 1 when the registrations' covariances describe their errors.
  double VarianceFactor() const { return dof_ > 0 ? chi2_ / dof_ : 1.0; }

 private:
  struct Keyframe {
    std::size_t frame = 0;
    core::Matrix6d covariance = core::Matrix6d::Zero();  // of the odometry edge into it
  };
  WindowOptions options_;
  std::deque<Keyframe> keyframes_;  // oldest first
  std::vector<core::Edge3> edges_;  // among the window's keyframes: odometry and extra
  double chi2_ = 0.0, dof_ = 0.0;   // over the kept extra edges
};

}  // namespace headway::odometry::internal
