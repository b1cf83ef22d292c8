#pragma once
// Global refinement of a laser pose graph by pairwise scan matching (Lu & Milios 1997): every
// node is matched by point-to-line ICP against its nearest nodes, and the graph of those
// relative poses is optimised. Submap loops fix the topology; this step makes the map consistent
// at the scale of single scans, where a submap (a blurred sum of 40 scans) is too coarse.
//
// Frames: points are in each node's laser frame (metres); poses are T_map_laser.

#include <Eigen/Core>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/pose_graph.hpp"
#include "headway/laser/slam.hpp"

namespace headway::laser::internal {

struct PairRefineResult {
  core::PoseGraph2 graph;       // the input's vertices refined; consecutive and pair edges
  std::size_t pairs = 0;        // ICP edges of the last round
  bool calibrated = false;      // odometry given and refine.calibrate_odometry on
  double odometry_scale = 1.0;  // as backend::OdometryCalibration
  double odometry_heading_per_metre = 0.0;
  // The odometry's noise found, as a share of the motion model's standard deviations (1: as
  // modelled or noisier; estimate_odometry_noise).
  double odometry_noise_share = 1.0;
};

// `points[id]`: the node's returns in its laser frame, for every vertex id of `graph` (ids index
// the vector). Consecutive vertices whose ICP fails keep the input graph's edge between them, so
// the graph stays connected. `graph.fixed` is kept.
// `odometry` (may be null): the wheel odometry's pose at every scan (indexed as `points`); with
// refine.calibrate_odometry, its motion between consecutive vertices joins the graph through one
// calibration (backend::OptimizeWithOdometryCalibration), weighted by `motion`.
PairRefineResult RefineByScanPairs(const core::PoseGraph2& graph,
                                   const std::vector<std::vector<Eigen::Vector2d>>& points,
                                   const std::vector<core::Pose2>* odometry,
                                   const std::vector<Eigen::Matrix3d>* match_information,
                                   const MotionModelOptions& motion,
                                   const PairRefineOptions& options, int threads);

}  // namespace headway::laser::internal
