// The laser SLAM's loop closure alone, fed by the front end on synthetic scans: the loops it
// accepts agree with the truth, optimisation brings the drifted laps together, candidates are
// confirmed by the nodes after them, and in a featureless corridor driven there and back no loop
// slides the map along the corridor.
#include "../../../lib/laser/src/loop_closure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../../../lib/laser/src/local_trajectory.hpp"
#include "headway/laser/odometry_noise.hpp"
#include "synthetic_world.hpp"

namespace headway::laser::internal {
namespace {

struct Closed {
  core::PoseGraph2 graph;
  std::vector<std::pair<int, int>> loops;
  SlamStats stats;
};

// The orchestration of RunLaserSlam without the refinement.
Closed Close(const std::vector<synthetic::Segment>& world, const std::vector<core::Pose2>& path,
             const std::vector<core::Pose2>& odom, const SlamOptions& o) {
  std::mt19937 rng(7);
  Closed c;
  LocalTrajectory front(o, path.size(), true, &c.stats);
  LoopCloser closer(o, 2, &c.stats);
  for (std::size_t k = 0; k < path.size(); ++k) {
    const core::Pose2 step = k > 0 ? odom[k - 1].Inverse() * odom[k] : core::Pose2();
    const auto added = front.Add(k, synthetic::CastScan(world, path[k], 0.01, rng, 0.1 * k),
                                 k > 0 ? &step : nullptr);
    if (!added.is_node) continue;
    const int id = static_cast<int>(k);
    if (added.previous_node < 0) {
      c.graph.vertices[id] = front.local()[k];
      c.graph.fixed.insert(id);
    } else {
      c.graph.vertices[id] = c.graph.vertices.at(added.previous_node) * added.relative;
      c.graph.edges.push_back({added.previous_node, id, added.relative, added.information});
    }
    ++c.stats.nodes;
    closer.NodeAdded();
    closer.SearchIfDue(id, added.points, added.normals, front, &c.graph);
    if (closer.OptimizationDue(false)) closer.Optimize(front, &c.graph);
  }
  if (closer.OptimizationDue(true)) closer.Optimize(front, &c.graph);
  c.loops = closer.Loops();
  return c;
}

// The truth relative pose of a loop edge, and the edge's measurement of it.
core::Pose2 EdgeError(const Closed& c, const std::vector<core::Pose2>& path, int from, int to) {
  for (const auto& e : c.graph.edges) {
    if (e.from == from && e.to == to) {
      return (path[static_cast<std::size_t>(from)].Inverse() * path[static_cast<std::size_t>(to)])
                 .Inverse() *
             e.T_from_to;
    }
  }
  ADD_FAILURE() << "no edge " << from << " -> " << to;
  return {};
}

// The largest translation error of a kept loop edge against the truth, metres.
double WorstLoopError(const Closed& c, const std::vector<core::Pose2>& path) {
  double worst = 0.0;
  for (const auto& [from, to] : c.loops) {
    worst = std::max(worst, EdgeError(c, path, from, to).translation().norm());
  }
  return worst;
}

// The loop edge's error against the truth in its own sigmas: sqrt(e^T I e).
double Whitened(const Closed& c, const std::vector<core::Pose2>& path, int from, int to) {
  for (const auto& e : c.graph.edges) {
    if (e.from != from || e.to != to) continue;
    const core::Pose2 err = EdgeError(c, path, from, to);
    const Eigen::Vector3d v(err.x(), err.y(), err.theta());
    return std::sqrt(v.dot(e.information * v));
  }
  return 0.0;
}

// No accepted loop claims, in its own sigmas, an offset the truth refutes (loop_reject_sigmas).
void ExpectLoopsWithinTheirSigmas(const Closed& c, const std::vector<core::Pose2>& path,
                                  const SlamOptions& o) {
  for (const auto& [from, to] : c.loops) {
    EXPECT_LT(Whitened(c, path, from, to), o.loop_reject_sigmas) << from << " -> " << to;
  }
}

// Two laps of the hall and their odometry, drifting 1.5 deg/m (seed 4).
struct Laps {
  std::vector<core::Pose2> path = synthetic::Path(2), odom;
  Laps() {
    OdometryNoise noise;
    noise.seed = 4;
    odom = NoisyOdometry(path, noise);
  }
};

// Two laps of the hall from odometry drifting 1.5 deg/m: loops within centimetres of the truth,
// none surer than its error allows, and the optimised graph far nearer the truth than the
// odometry.
TEST(LoopCloser, AcceptedLoopsAgreeWithTheTruth) {
  const Laps laps;
  const auto& path = laps.path;
  const auto& odom = laps.odom;
  const Closed c = Close(synthetic::World(), path, odom, SlamOptions{});
  ASSERT_GT(c.loops.size(), 5u);
  EXPECT_GE(c.stats.loop_candidates, c.loops.size());
  std::vector<double> xy, th;  // metres, radians
  for (const auto& [from, to] : c.loops) {
    const core::Pose2 err = EdgeError(c, path, from, to);
    xy.push_back(err.translation().norm());
    th.push_back(std::abs(err.theta()));
  }
  std::sort(xy.begin(), xy.end());
  std::sort(th.begin(), th.end());
  // Measured: 422 loops, median 1.6 cm / 0.004 rad, worst 12 cm / 0.027 rad (the loop's error
  // includes the front end's drift inside the submap). None lies beyond 2.8 of its own sigmas:
  // an edge is as sure as its information says, under loop_reject_sigmas (5).
  EXPECT_LT(xy[xy.size() / 2], 0.03);
  EXPECT_LT(th[th.size() / 2], 0.01);
  EXPECT_LT(xy.back(), 0.25);
  ExpectLoopsWithinTheirSigmas(c, path, SlamOptions{});
  double worst = 0.0;
  for (const auto& [id, pose] : c.graph.vertices) {
    const core::Pose2 truth = path[0].Inverse() * path[static_cast<std::size_t>(id)];
    worst = std::max(worst, (pose.translation() - truth.translation()).norm());
  }
  double odometry_worst = 0.0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const core::Pose2 truth = path[0].Inverse() * path[k], est = odom[0].Inverse() * odom[k];
    odometry_worst = std::max(odometry_worst, (est.translation() - truth.translation()).norm());
  }
  // Measured: 0.33 m (the loops only; the refinement takes the rest), odometry 16.3 m.
  EXPECT_LT(worst, 0.5);
  EXPECT_LT(worst, 0.1 * odometry_worst);
}

// A 20 m cap on the loop window, where the path alone would open the windows metres wide.
SlamOptions WideWindow() {
  SlamOptions o;
  o.loop_linear = 20.0;
  return o;
}

// More than five loops kept on the laps, each within 0.25 m of the truth (as
// AcceptedLoopsAgreeWithTheTruth) and within its own sigmas.
void ExpectLoopsRight(const Closed& c, const Laps& laps, const SlamOptions& o) {
  EXPECT_GT(c.loops.size(), 5u);
  EXPECT_LT(WorstLoopError(c, laps.path), 0.25);  // metres
  ExpectLoopsWithinTheirSigmas(c, laps.path, o);
}

// loop_window_from_loops with a 20 m cap: after the first loops the hall's windows follow its
// small corrections, and every loop still agrees with the truth as with the 4 m default.
TEST(LoopCloser, WindowFromTheKeptLoopsKeepsTheLoopsRight) {
  const Laps laps;
  SlamOptions o = WideWindow();
  o.loop_window_from_loops = true;
  ExpectLoopsRight(Close(synthetic::World(), laps.path, laps.odom, o), laps, o);
}

// loop_window_path: once the laps' loops are kept, a window grows only with the unanchored path
// on either side, not with every metre since the submap's own last loop. With a 20 m cap (where
// the path alone would open the windows metres wide) the windows are narrower on the mean and
// every loop still agrees with the truth.
TEST(LoopCloser, WindowFromTheUnanchoredPathIsNarrower) {
  const Laps laps;
  SlamOptions o = WideWindow();
  o.loop_window_path = false;
  const Closed wide = Close(synthetic::World(), laps.path, laps.odom, o);
  o.loop_window_path = true;
  const Closed c = Close(synthetic::World(), laps.path, laps.odom, o);
  ASSERT_GT(wide.stats.loop_searches, 0u);
  ASSERT_GT(c.stats.loop_searches, 0u);
  const double mean_wide = wide.stats.loop_window_sum / wide.stats.loop_searches;
  const double mean_path = c.stats.loop_window_sum / c.stats.loop_searches;
  // Measured: 0.39 m against 1.88 m (441 loops kept against 537).
  EXPECT_LT(mean_path, 0.5 * mean_wide) << mean_path << " m against " << mean_wide << " m";
  ExpectLoopsRight(c, laps, o);
}

// A 60 m corridor with closed ends, driven to the far end and back from odometry 5 % long and
// drifting in heading: on the way back every submap of the way out aliases along its length.
// With front_end.fuse a loop keeps the drift prior along what its scan does not constrain, so no
// accepted loop may claim, in its own sigmas, an offset the truth refutes (a confident wrong loop
// folds the map).
TEST(LoopCloser, NoLoopSlidesAlongAFeaturelessCorridor) {
  std::vector<core::Pose2> path;
  for (int k = 0; k <= 540; ++k) path.emplace_back(3.0 + 0.1 * k, 0.0, 0.0);
  for (int k = 0; k <= 540; ++k) path.emplace_back(57.0 - 0.1 * k, 0.3, M_PI);
  OdometryNoise noise;
  noise.seed = 5;
  noise.heading_drift = 0.005;
  const auto odom = NoisyOdometry(path, noise);
  SlamOptions o;
  o.front_end.fuse = "true";
  const Closed c = Close(synthetic::Corridor(60.0, 4.0), path, odom, o);
  // Measured: 734 loops of 736 candidates, up to 1.18 m off the truth, each along the corridor
  // where it keeps the prior and holds no information; in its own sigmas none is beyond 1.9.
  ExpectLoopsWithinTheirSigmas(c, path, o);
  EXPECT_GT(c.stats.loop_candidates, 0u);
}

// Searched only every 10th node, with nodes 0.1 m apart and a distinct view 10 x 0.05 = 0.5 m
// away: a candidate awaiting confirmation has the nodes from 0.5 m on searched against its
// submap, so loops are confirmed off the rhythm, and none of them disagrees with the truth.
TEST(LoopCloser, CandidatesAreConfirmedByTheNextNodes) {
  const Laps laps;
  SlamOptions o;
  o.loop_every = 10;
  o.node_translation = 0.05;  // every pose is still a node
  const Closed c = Close(synthetic::World(), laps.path, laps.odom, o);
  EXPECT_GT(c.stats.loop_confirm_searches, 0u);
  // Every pose is a node here (0.1 m apart), so node id k is the (k + 1)-th node.
  std::size_t off_rhythm = 0;
  for (const auto& [from, to] : c.loops) {
    if ((to + 1) % o.loop_every != 0) ++off_rhythm;
  }
  EXPECT_GT(off_rhythm, 0u);
  ExpectLoopsWithinTheirSigmas(c, laps.path, o);
}

// A loop threshold above what any match in the hall scores finds nothing; with
// loop_score_from_front_end the front end's own mean score is the threshold, and the loops it
// then accepts agree with the truth.
TEST(LoopCloser, ThresholdFromTheFrontEndsScores) {
  const Laps laps;
  SlamOptions o;
  o.loop_min_score = 0.99;
  EXPECT_EQ(Close(synthetic::World(), laps.path, laps.odom, o).loops.size(), 0u);
  o.loop_score_from_front_end = true;
  const Closed c = Close(synthetic::World(), laps.path, laps.odom, o);
  EXPECT_GT(c.loops.size(), 5u);
  ExpectLoopsWithinTheirSigmas(c, laps.path, o);
}

// The loop search's windows and checks are refused out of range, each naming itself; the
// defaults and the shipped outdoor preset's values pass.
TEST(LoopCloser, OptionsOutOfRangeAreRefused) {
  SlamOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.loop_linear = 20.0;
  o.loop_search_radius = 30.0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  const auto refused = [&](auto set, const char* name) {
    SlamOptions bad;
    set(bad);
    std::string reason;
    EXPECT_FALSE(bad.IsValid(&reason)) << name;
    EXPECT_NE(reason.find(name), std::string::npos) << reason;
  };
  refused([](SlamOptions& b) { b.loop_linear = -3.0; }, "loop_linear");
  refused([](SlamOptions& b) { b.loop_linear = 0.1; }, "loop_linear");  // under loop_linear_min
  refused([](SlamOptions& b) { b.loop_angular = 4.0; }, "loop_angular");
  refused([](SlamOptions& b) { b.loop_linear_per_metre = -0.1; }, "loop_linear_per_metre");
  refused([](SlamOptions& b) { b.loop_search_radius = 0.0; }, "loop_search_radius");
  refused([](SlamOptions& b) { b.loop_min_overlap = 1.5; }, "loop_min_overlap");
  refused([](SlamOptions& b) { b.loop_consistency_xy = 0.0; }, "loop_consistency_xy");
  refused([](SlamOptions& b) { b.loop_reject_sigmas = 0.0; }, "loop_reject_sigmas");
}

}  // namespace
}  // namespace headway::laser::internal
