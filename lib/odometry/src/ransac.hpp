#pragma once
// RANSAC over 3D-3D correspondences with 3-point samples and Kabsch (SVD, reflection fixed).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::odometry::internal {

struct RansacResult {
  bool ok = false;
  core::Pose3 T_ref_cur;     // maps current-frame points onto reference-frame points
  std::vector<int> inliers;  // indices into the correspondences
  int iterations = 0;
};

// Least-squares rigid motion (Kabsch/Umeyama without scale) mapping `cur` onto `ref`.
core::Pose3 Kabsch(const std::vector<Eigen::Vector3d>& ref,
                   const std::vector<Eigen::Vector3d>& cur);

// The same with a weight per correspondence (SVD of the weighted cross-covariance, reflection
// fixed).
core::Pose3 WeightedKabsch(const std::vector<Eigen::Vector3d>& ref,
                           const std::vector<Eigen::Vector3d>& cur,
                           const std::vector<double>& weights);

RansacResult EstimateRigidRansac(const std::vector<Eigen::Vector3d>& ref,
                                 const std::vector<Eigen::Vector3d>& cur,
                                 const RansacOptions& options, double focal_px, std::uint64_t seed);

}  // namespace headway::odometry::internal
