// The laser SLAM's front end alone: the motion filter and the submaps it builds, what a match in
// a featureless corridor constrains, and the error when the submaps outgrow their memory.
#include "../../../lib/laser/src/local_trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "headway/laser/odometry_noise.hpp"
#include "synthetic_world.hpp"

namespace headway::laser::internal {
namespace {

using synthetic::CastScan;

// Feeds `path`'s scans, with odometry `odom`, to a front end.
struct Fed {
  std::vector<LocalTrajectory::Added> added;
  std::vector<core::LaserScan> scans;
};
Fed Feed(LocalTrajectory& front, const std::vector<synthetic::Segment>& world,
         const std::vector<core::Pose2>& path, const std::vector<core::Pose2>& odom, int seed) {
  std::mt19937 rng(seed);
  Fed fed;
  for (std::size_t k = 0; k < path.size(); ++k) {
    fed.scans.push_back(CastScan(world, path[k], 0.01, rng, 0.1 * k));
    const core::Pose2 step = k > 0 ? odom[k - 1].Inverse() * odom[k] : core::Pose2();
    fed.added.push_back(front.Add(k, fed.scans.back(), k > 0 ? &step : nullptr));
  }
  return fed;
}

// One lap of the hall, 0.1 m steps, exact odometry: a node every 0.25 m (every third scan),
// every scan hanging from the newest node at or before it, submaps of 10 nodes overlapping by
// half, and the poses within centimetres of the truth.
TEST(LocalTrajectory, MotionFilterAndSubmaps) {
  const auto path = synthetic::Path(1);
  SlamOptions o;
  o.node_translation = 0.25;
  o.node_rotation = 1.0;
  o.scans_per_submap = 10;
  SlamStats stats;
  LocalTrajectory front(o, path.size(), true, &stats);
  const Fed fed = Feed(front, synthetic::World(), path, path, 1);
  int last = -1;
  std::size_t nodes = 0;
  double worst = 0.0;        // metres
  std::vector<double> rels;  // metres, error of the relative pose over 10 scans (1 m)
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (fed.added[k].is_node) {
      EXPECT_EQ(fed.added[k].previous_node, last);
      last = static_cast<int>(k);
      ++nodes;
    }
    EXPECT_EQ(front.node_of()[k], last);
    // The front end's frame is the first scan's.
    const core::Pose2 truth = path[0].Inverse() * path[k];
    worst = std::max(worst, (front.local()[k].translation() - truth.translation()).norm());
    if (k >= 10) {
      const core::Pose2 rt = path[k - 10].Inverse() * path[k];
      const core::Pose2 re = front.local()[k - 10].Inverse() * front.local()[k];
      rels.push_back((rt.Inverse() * re).translation().norm());
    }
  }
  // 0.1 m steps reach 0.25 m at the third (0.3 m); corners add none (node_rotation is 1 rad).
  EXPECT_NEAR(static_cast<double>(nodes), path.size() / 3.0, 0.05 * path.size());
  // The front end alone, over 1 m of path: measured 1.05 cm median, 3.0 cm at the 90th
  // percentile. Its worst (0.29 m, 0.12 rad, where a 90-degree turn in one step shows the
  // scan what the submap never saw) and the 0.97 m it drifts over the lap are what loops and the
  // refinement repair (LoopCloser's tests, LaserSlam.ClosesLoopsOnASyntheticHall).
  std::sort(rels.begin(), rels.end());
  EXPECT_LT(rels[rels.size() / 2], 0.02);
  EXPECT_LT(rels[rels.size() * 9 / 10], 0.05);
  EXPECT_LT(worst, 2.0);
  EXPECT_EQ(stats.scans_matched, path.size() - 1);
  ASSERT_GT(front.submaps().size(), 3u);
  for (std::size_t i = 0; i + 1 < front.submaps().size(); ++i) {
    const Submap& s = *front.submaps()[i];
    if (!s.finished) continue;
    ASSERT_EQ(s.nodes.size(), 10u);
    EXPECT_EQ(s.reference, s.nodes[5]);
    EXPECT_EQ(front.submaps()[i + 1]->nodes.front(), s.nodes[5]);  // started halfway
    EXPECT_TRUE(s.matcher != nullptr);                             // loop closure is on
  }
  EXPECT_GT(front.driven().back(), 0.9 * 2 * (16.0 + 8.4));
}

// A 200 m corridor, 4 m wide, driven 20 m from x = 20 with odometry 5 % long: no end within the
// laser's forward view, so a scan fixes the cross-corridor position and the heading only. With
// front_end.fuse the along-corridor position follows the odometry (the matcher cannot slide it),
// the scans count as degenerate, and each node edge's information across the corridor dwarfs
// that along it.
// The motion filter run on odometry alone (what match_nodes_only: auto decides by): steps of
// 1/64 m (exact in binary) make a node every 7th scan (0.109 m), a turn of 0.03 rad a node
// every 2nd, and with node_seconds every scan past it.
TEST(LocalTrajectory, CountsTheNodesTheOdometryMakes) {
  SlamOptions o;
  std::vector<core::LaserScan> scans(71);
  std::vector<core::Pose2> straight, turning;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    scans[k].stamp = 0.05 * static_cast<double>(k);
    straight.emplace_back(static_cast<double>(k) / 64.0, 0.0, 0.0);
    turning.emplace_back(0.0, 0.0, 0.03 * static_cast<double>(k));
  }
  EXPECT_EQ(CountOdometryNodes(scans, straight, o), 11u);  // scans 0, 7, ..., 70
  EXPECT_EQ(CountOdometryNodes(scans, turning, o), 36u);   // 0, 2, ..., 70
  o.node_seconds = 0.01;
  EXPECT_EQ(CountOdometryNodes(scans, straight, o), scans.size());
  EXPECT_TRUE(MovedEnough(core::Pose2(0.1, 0.0, 0.0), 0.0, SlamOptions{}));
  EXPECT_FALSE(MovedEnough(core::Pose2(0.099, 0.0, 0.049), 4.9, SlamOptions{}));
}

TEST(LocalTrajectory, CorridorMatchConstrainsAcrossNotAlong) {
  std::vector<core::Pose2> path;
  for (int k = 0; k <= 200; ++k) path.emplace_back(20.0 + 0.1 * k, 0.3, 0.0);
  OdometryNoise noise;
  noise.scale_error = 0.05;
  noise.heading_drift = 0.0;
  noise.seed = 3;
  const auto odom = NoisyOdometry(path, noise);
  SlamOptions o;
  o.front_end.fuse = "true";
  SlamStats stats;
  LocalTrajectory front(o, path.size(), true, &stats);
  const Fed fed = Feed(front, synthetic::Corridor(200.0, 4.0), path, odom, 2);
  const core::Pose2 end = path.front().Inverse() * path.back();
  const core::Pose2 odom_end = odom.front().Inverse() * odom.back();
  const core::Pose2 est = front.local().back();  // the front end's frame is the first scan's
  // Along: as the odometry (21.0 m for 20 m; measured 20.78: the grazing returns far along the
  // walls pull a little), not the truth; across and heading: as the truth.
  EXPECT_NEAR(est.x(), odom_end.x(), 0.3) << "truth " << end.x();
  EXPECT_NEAR(est.y(), end.y(), 0.03);
  EXPECT_NEAR(est.theta(), end.theta(), 0.01);
  EXPECT_GT(stats.scans_degenerate, 0.9 * (path.size() - 1));
  int edges = 0;
  for (const auto& a : fed.added) {
    if (a.previous_node < 0) continue;
    ++edges;
    // Along: at most the odometry's information alone, 1 / (0.1 x 0.105 m + 1 cm)^2 for one
    // 0.105 m step (the motion model's defaults; half that for a node two steps on); across,
    // the match adds its share (floored at 2 cm).
    const double odometry_only = 1.0 / std::pow(0.1 * 0.105 + 0.01, 2);
    EXPECT_LT(a.information(0, 0), 1.05 * odometry_only);
    EXPECT_GT(a.information(1, 1), 1.5 * a.information(0, 0));
  }
  EXPECT_GT(edges, 100);
  // The plain front end, which keeps whatever the matcher finds, slides back to where it
  // started (measured x = 0.003 m after 20 m).
  SlamStats plain_stats;
  LocalTrajectory plain(SlamOptions{}, path.size(), true, &plain_stats);
  Feed(plain, synthetic::Corridor(200.0, 4.0), path, odom, 2);
  EXPECT_LT(plain.local().back().x(), 1.0);
}

// front_end.heading_bias: two laps of the hall with odometry turning 1.5 deg per metre too far
// (and the benchmark's white noise): the estimate comes out near the bias (measured 0.0248 rad/m
// for 0.026: the prior around 0 pulls a little), and with unbiased odometry near zero.
TEST(LocalTrajectory, EstimatesTheOdometrysHeadingBias) {
  const auto path = synthetic::Path(2);
  auto run = [&](double drift, bool estimate) {
    OdometryNoise noise;
    noise.heading_drift = drift;
    noise.seed = 7;
    const auto odom = NoisyOdometry(path, noise);
    SlamOptions o;
    o.front_end.heading_bias = estimate;
    SlamStats stats;
    LocalTrajectory front(o, path.size(), true, &stats);
    Feed(front, synthetic::World(), path, odom, 3);
    return front.heading_bias();
  };
  EXPECT_NEAR(run(0.026, true), 0.026, 0.004);
  EXPECT_NEAR(run(0.0, true), 0.0, 0.004);
  EXPECT_EQ(run(0.026, false), 0.0);
}

// With a budget smaller than one submap the front end stops with an error naming the cause.
TEST(LocalTrajectory, SubmapsBeyondTheMemoryBudgetAreAnError) {
  const auto path = synthetic::Path(1);
  SlamOptions o;
  o.max_memory_gb = 1e-5;  // 10 kB: a 20 m x 12 m hall at 5 cm needs about 100 kB per submap
  SlamStats stats;
  LocalTrajectory front(o, path.size(), true, &stats);
  try {
    Feed(front, synthetic::World(), path, path, 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lost track"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace headway::laser::internal
