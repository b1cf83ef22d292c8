#pragma once
// Point-to-plane ICP with projective data association: source points (the current frame's
// voxel cloud) are projected into the reference frame's vertex/normal maps.

#include "depth_maps.hpp"
#include "headway/core/pose.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::odometry::internal {

struct IcpResult {
  bool ok = false;
  core::Pose3 T_ref_cur;
  core::Matrix6d information = core::Matrix6d::Zero();  // (translation, rotation), 1/m^2, 1/rad^2
  int correspondences = 0;
  double rms = 0.0;  // residual in units of the noise model (about 1 when it fits)
};

// 3D feature correspondences (RANSAC inliers) that join the ICP cost as point-to-point terms:
// a roadway is a corridor, along whose axis the depth alone constrains nothing.
struct FeaturePairs {
  std::vector<Eigen::Vector3d> ref, cur;
  std::vector<double> pixel_sigma;  // keypoint position noise of each pair, pixels
  double focal = 500.0;             // pixels, for the keypoints' noise across the viewing ray
};

// Minimises, over T_ref_cur, the point-to-plane distances of the current cloud to the reference
// maps plus the point-to-point distances of the feature pairs, each divided by its depth noise
// (sigma = depth_noise * z^2, floored), with a Huber loss.
// A prior on T_ref_cur (e.g. the constant-velocity prediction) with its information, for when
// no features constrain the motion: along a corridor the depth alone cannot.
struct MotionPrior {
  bool enabled = false;
  core::Pose3 T_ref_cur;
  core::Matrix6d information = core::Matrix6d::Zero();
};

// Without depth maps (null), the feature pairs alone are refined (Gauss-Newton on the same
// whitened residuals).
IcpResult RefineIcp(const DepthMaps* reference, const DepthMaps* current, const core::Pose3& init,
                    const FeaturePairs& features, const IcpOptions& options,
                    const MotionPrior& prior = {});

}  // namespace headway::odometry::internal
