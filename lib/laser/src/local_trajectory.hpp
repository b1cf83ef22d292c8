#pragma once
// The laser SLAM's front end (Cartographer's local trajectory builder): each scan predicted by
// the odometry or at constant velocity, matched against the oldest active submap (correlative
// search, then Ceres), optionally fused with the prediction by the match's information
// (FrontEndOptions), passed through the motion filter, and, when it becomes a node, inserted into
// the active submaps. It knows nothing of loops or of the pose graph: a node comes out as the
// relative pose from the previous node and that edge's information.
//
// Frames: `local` poses are T_local_laser, the front end's own frame (the first scan's laser
// frame); the pose graph places the nodes in the map frame.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/scan.hpp"
#include "headway/laser/slam.hpp"
#include "probability_grid.hpp"
#include "scan_matching.hpp"

namespace headway::laser::internal {

struct Submap {
  std::unique_ptr<ProbabilityGrid> grid;
  std::vector<int> nodes;  // scan indices inserted
  bool finished = false;
  std::unique_ptr<BranchAndBoundMatcher> matcher;  // once finished, with loop closure on
  int reference = -1;                              // middle node, the loop edges' origin
  Eigen::Vector2d center{0.0, 0.0};                // mean node position, local frame
  // Path length (m) up to the newest node tied to this submap by a loop that survived an
  // optimisation; -1 before any. The loop search window grows with the path driven since then.
  double anchored_driven = -1.0;
};

// Returns within [min_range, max_range] of `options`, laser frame, for matching.
std::vector<Eigen::Vector2d> MatchPoints(const core::LaserScan& scan, const SlamOptions& options);

// The motion filter: a scan `moved` (relative pose) and `seconds` from the last node becomes a
// node (node_translation, node_rotation, node_seconds).
bool MovedEnough(const core::Pose2& moved, double seconds, const SlamOptions& options);

// How many of `scans` the motion filter makes nodes when run on `odometry` (one pose per scan):
// what match_nodes_only: auto decides by.
std::size_t CountOdometryNodes(const std::vector<core::LaserScan>& scans,
                               const std::vector<core::Pose2>& odometry,
                               const SlamOptions& options);

class LocalTrajectory {
 public:
  // `scans`: how many will be added; `with_odometry`: each Add brings the odometry's step.
  // The stats' scans_* counts and the match score are kept in `stats`.
  LocalTrajectory(const SlamOptions& options, std::size_t scans, bool with_odometry,
                  SlamStats* stats);

  struct Added {
    bool is_node = false;
    // For a node after the first: the previous node, the pose relative to it, and the edge's
    // information (in the residual's frame, the new node's).
    int previous_node = -1;
    core::Pose2 relative;
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
    // The part of `information` the scan matches give, without the odometry's (with
    // front_end.fuse; otherwise `information` itself: the edge holds no odometry).
    Eigen::Matrix3d match_information = Eigen::Matrix3d::Zero();
    // The returns matched (laser frame) and, with front_end.fuse, their normals.
    std::vector<Eigen::Vector2d> points, normals;
  };

  // Scan `k` (they come in order, from 0); `odometry_step` is T_prev_curr of the odometry from
  // scan k-1, or null without odometry. Throws std::runtime_error when the submaps outgrow
  // max_memory_gb (the matcher has lost track).
  Added Add(std::size_t k, const core::LaserScan& scan, const core::Pose2* odometry_step);

  const std::vector<core::Pose2>& local() const { return local_; }
  // Path length of the front end up to each scan, metres.
  const std::vector<double>& driven() const { return driven_; }
  // The node each scan hangs from (-1 for scans not yet added).
  const std::vector<int>& node_of() const { return node_of_; }
  // Every submap, oldest first; the loop closer sets their anchored_driven.
  const std::vector<std::unique_ptr<Submap>>& submaps() const { return submaps_; }
  double mean_match_score() const { return scored_ ? score_sum_ / scored_ : 0.0; }
  // With front_end.heading_bias: the odometry's heading bias estimated so far, radians per metre
  // driven (odometry turn = true turn + bias x distance); 0 without.
  double heading_bias() const { return heading_bias_; }

 private:
  // Places scan k by the prediction from scan k-1 (local_, covariance_, the chain since the
  // last node).
  void Predict(std::size_t k, const core::Pose2* odometry_step);
  // Then by the match of its returns (`points`, `normals` as in Added); returns the information
  // of the match kept.
  Eigen::Matrix3d MatchScan(std::size_t k, const core::Pose2* odometry_step,
                            const std::vector<Eigen::Vector2d>& points,
                            const std::vector<Eigen::Vector2d>& normals);
  bool MovedEnough(const core::Pose2& pose, double stamp) const;
  // With front_end.heading_bias: the odometry's heading bias per metre, from scan k's step.
  void UpdateHeadingBias(std::size_t k, const core::Pose2& odometry_step, double length);
  void Insert(std::size_t k, const core::LaserScan& scan);
  void CheckMemory(std::size_t k) const;

  const SlamOptions o_;
  // front_end.fuse as RunLaserSlam resolved it: "true"; "false" and an unresolved "auto" are off.
  const bool fuse_;
  const bool with_odometry_;
  // match_nodes_only as RunLaserSlam resolved it, with odometry.
  const bool match_nodes_only_;
  SlamStats* stats_;
  const MotionModelOptions& motion_;  // o_'s, for odometry or constant velocity
  const RefineWeights weights_;
  const double cap_;     // the matcher's distance cap, metres
  const double budget_;  // bytes the submaps may hold
  std::vector<core::Pose2> local_;
  std::vector<Eigen::Matrix3d> covariance_;  // of local_[k]
  std::vector<int> node_of_;
  std::vector<double> driven_;
  std::vector<std::unique_ptr<Submap>> submaps_;
  std::vector<Submap*> active_;
  int last_node_ = -1;
  double last_node_stamp_ = 0.0;
  // The relative pose from the last node to the current scan, by the prediction's steps, and its
  // covariance in the last node's frame: the odometry part of the next node edge.
  core::Pose2 chain_;
  Eigen::Matrix3d chain_covariance_ = Eigen::Matrix3d::Zero();
  std::size_t finished_bytes_ = 0;  // held by finished submaps and their matchers
  double score_sum_ = 0.0;
  std::size_t scored_ = 0;
  // Each scan's heading by its own match (NaN where the match was refused or not made), and the
  // odometry's heading bias (radians per metre driven) with its least-squares sums.
  std::vector<double> matched_heading_;
  double heading_bias_ = 0.0, bias_rd_ = 0.0, bias_dd_ = 0.0;
};

}  // namespace headway::laser::internal
