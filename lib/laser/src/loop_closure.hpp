#pragma once
// The laser SLAM's loop closure and global optimisation: a node is searched by branch and bound
// against the finished submaps near it, in a window that grows with the unanchored path between
// them (since the submap's newest loop, or between the kept loops nearest each: loop_window_path);
// a candidate is refined with Ceres, checked for overlap, (with front_end.fuse) gated on the drift
// and refused on the window's edge, and kept only when another candidate from a distinct view
// within loop_confirm_nodes implies the same correction (such views are searched against the
// candidate's submap until then). Optimisation is the SE(2) pose graph of `optimize` with a robust
// loss on loop edges; loops whose whitened residual then exceeds loop_reject_sigmas are removed.
//
// Frames: graph vertices are T_map_laser; a loop edge runs from a submap's reference node to the
// node, its measurement in the reference node's frame.

#include <Eigen/Core>
#include <set>
#include <utility>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/pose_graph.hpp"
#include "headway/laser/slam.hpp"
#include "local_trajectory.hpp"

namespace headway::laser::internal {

class LoopCloser {
 public:
  // `threads` searches in parallel; the loop counts and timings are kept in `stats`.
  LoopCloser(const SlamOptions& options, int threads, SlamStats* stats);

  // Searches node `id`, whose matched returns (laser frame) and their normals (with
  // front_end.fuse) are given, against the finished submaps of `front`; adds the loops it
  // accepts to `graph`, which holds the node already.
  // `confirming_only`: only against the submaps of candidates awaiting confirmation.
  void Search(int id, const std::vector<Eigen::Vector2d>& points,
              const std::vector<Eigen::Vector2d>& normals, const LocalTrajectory& front,
              core::PoseGraph2* graph, bool confirming_only = false);
  // After NodeAdded: every loop_every-th node is searched against every submap near it. A
  // candidate found within the last loop_every * loop_confirm_nodes nodes awaits a second that
  // agrees with it from a distinct view (Distinct); a node in between that is such a view is
  // searched too, against the submaps of those candidates only. Where nodes lie a metre apart,
  // the next node can then confirm a revisit a few nodes long, or one at the end of a log; where
  // they lie 0.1 m apart nothing changes.
  void SearchIfDue(int id, const std::vector<Eigen::Vector2d>& points,
                   const std::vector<Eigen::Vector2d>& normals, const LocalTrajectory& front,
                   core::PoseGraph2* graph);

  void NodeAdded() { ++nodes_since_optimization_; }
  // New loops exist and optimize_every nodes passed (`at_end`: new loops exist).
  bool OptimizationDue(bool at_end) const;
  // Optimises `graph`, drops the loops that disagree with it, and anchors each submap at its
  // newest kept loop.
  void Optimize(const LocalTrajectory& front, core::PoseGraph2* graph);

  // (submap reference node, node) of the loop edges in the graph.
  std::vector<std::pair<int, int>> Loops() const {
    return {loop_edges_.begin(), loop_edges_.end()};
  }

 private:
  // A loop candidate awaiting confirmation: the edge and the correction it implies.
  struct Pending {
    core::Edge2 edge;
    core::Pose2 correction;      // predicted pose in the submap^-1 * found pose
    std::size_t node_count = 0;  // nodes in the graph when it was found
    double driven = 0.0;         // metres driven to its node
    double span = 0.0;           // metres of path its window grew with (Search)
    bool accepted = false;
  };
  // A candidate for node `id` at `found` in a submap, or why not (false).
  bool Verify(const core::Pose2& predicted, const Eigen::Vector2d& window, const Match& found,
              const Eigen::Matrix3d& match_information, core::Pose2* measured,
              Eigen::Matrix3d* information);
  bool Consistent(const core::Pose2& a, const core::Pose2& b) const;
  // Metres of loop window per metre driven since a submap's anchor.
  double WindowRate() const;
  bool Awaiting(const Pending& p) const;
  // A node (the graph's node_count-th, `driven` metres along) is a view distinct from candidate
  // `a`'s when loop_every nodes apart (as the regular searches are), or loop_every *
  // node_translation metres apart (0.3 m: where nodes are sparse, as in logs of scans a metre
  // apart, the next node). Nearer, it sees nearly the same scan, and a place that aliases would
  // confirm itself.
  bool Distinct(const Pending& a, std::size_t node_count, double driven) const;
  // `p` awaits confirmation and the current node, `driven` metres along, may give it.
  bool CanConfirm(const Pending& p, double driven) const;
  void Accept(Pending& p, core::PoseGraph2* graph);
  // loop_window_path: metres of unanchored path between the node `driven` metres along and the
  // submap whose reference node lies `reference_driven` metres along.
  double UnanchoredPath(double driven, double reference_driven) const;

  const SlamOptions o_;
  // front_end.fuse as RunLaserSlam resolved it: "true"; "false" and an unresolved "auto" are off.
  const bool fuse_;
  const int threads_;
  SlamStats* stats_;
  const RefineWeights weights_;
  const double cap_;  // the matcher's distance cap, metres
  std::vector<Pending> pending_;
  // Each kept loop's correction per metre of its span.
  std::vector<double> rates_;
  std::set<std::pair<int, int>> loop_edges_;  // (from, to) of the loop edges in the graph
  // loop_window_path's anchors: the loop edges in the graph that pin their node in every
  // direction (Accept), and the metres driven to their nodes.
  std::set<std::pair<int, int>> anchor_edges_;
  std::multiset<double> anchors_;
  std::size_t nodes_since_optimization_ = 0, loops_since_optimization_ = 0;
};

}  // namespace headway::laser::internal
