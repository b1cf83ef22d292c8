#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../../lib/laser/src/pair_refinement.hpp"
#include "../../../lib/laser/src/probability_grid.hpp"
#include "../../../lib/laser/src/scan_matching.hpp"
#include "headway/laser/occupancy.hpp"
#include "headway/laser/odometry_noise.hpp"
#include "headway/laser/slam.hpp"
#include "synthetic_world.hpp"
#include "test_helpers.hpp"

namespace headway::laser {
namespace {

using synthetic::CastScan;
using synthetic::Path;
using synthetic::World;

// `path`'s scans cast in `world` with 1 cm of range noise, `dt` seconds apart.
std::vector<core::LaserScan> CastAlong(const std::vector<synthetic::Segment>& world,
                                       const std::vector<core::Pose2>& path, std::mt19937& rng,
                                       double dt) {
  std::vector<core::LaserScan> scans;
  for (std::size_t k = 0; k < path.size(); ++k) {
    scans.push_back(CastScan(world, path[k], 0.01, rng, dt * static_cast<double>(k)));
  }
  return scans;
}

TEST(Occupancy, WallsOccupiedInteriorFreeOutsideUnknown) {
  std::mt19937 rng(1);
  const auto world = World();
  std::vector<ScanInMap> scans;
  for (const auto& p : Path(1)) {
    if (scans.size() % 5 == 0)
      scans.push_back(ProjectScan(CastScan(world, p, 0.0, rng, 0), p, 30, 30));
    else
      scans.emplace_back(ScanInMap{p.translation(), {}, {}});
  }
  const core::OccupancyGrid g = BuildOccupancyGrid(scans);
  auto at = [&](double x, double y) {
    const auto c = g.CellOf({x, y});
    return c ? g.at(c->x(), c->y()) : core::kUnknownOccupancy;
  };
  EXPECT_GE(at(0.0, -6.01), 65);                      // outer wall
  EXPECT_GE(at(0.0, -2.49), 65);                      // inner block wall, seen from the corridor
  EXPECT_LE(at(0.0, -4.0), 19);                       // corridor
  EXPECT_EQ(at(0.0, 0.0), core::kUnknownOccupancy);   // inside the block: never seen
  EXPECT_EQ(at(0.0, -7.0), core::kUnknownOccupancy);  // beyond the outer wall
}

TEST(Occupancy, NoReturnOnlyClears) {
  core::LaserScan s;
  s.angle_min = 0;
  s.angle_increment = 0.01;
  s.range_min = 0.1;
  s.range_max = 10.0;
  s.ranges = {10.0f, 10.0f};  // no returns
  const auto in_map = ProjectScan(s, core::Pose2(0, 0, 0), 8.0, 5.0);
  EXPECT_TRUE(in_map.hits.empty());
  ASSERT_EQ(in_map.clears.size(), 2u);
  EXPECT_NEAR(in_map.clears[0].x(), 5.0, 1e-9);
  const core::OccupancyGrid g = BuildOccupancyGrid({in_map, in_map, in_map, in_map});
  for (auto v : g.data()) EXPECT_TRUE(v == core::kUnknownOccupancy || v <= 19);
}

// The body's path, behind a forward-mounted laser, is inside the map and free; a cell a beam hit
// stays occupied whatever the body path says.
TEST(Occupancy, BodyPathIsFreeAndInsideTheMap) {
  core::LaserScan s;
  s.angle_min = -0.1;
  s.angle_increment = 0.1;
  s.range_min = 0.1;
  s.range_max = 10.0;
  s.ranges = {3.0f, 3.0f, 3.0f};  // a wall 3 m ahead of a laser at x = 4
  const auto in_map = ProjectScan(s, core::Pose2(4, 0, 0), 8.0, 5.0);
  const std::vector<Eigen::Vector2d> body{{0, 0}, {7, 0}};
  const core::OccupancyGrid g = BuildOccupancyGrid({in_map}, {}, body);
  auto at = [&](double x, double y) {
    const auto c = g.CellOf({x, y});
    return c ? g.at(c->x(), c->y()) : std::int8_t{-100};
  };
  EXPECT_EQ(at(0.0, 0.0), 12);  // free (clamp_min), inside the grid
  EXPECT_EQ(at(0.3, 0.3), 12);  // within 0.5 m
  EXPECT_EQ(at(0.0, 0.6), core::kUnknownOccupancy);
  EXPECT_GE(at(7.0, 0.0), 65);  // the wall cell keeps its hit
  OccupancyOptions off;
  off.body_radius = 0;
  EXPECT_EQ(BuildOccupancyGrid({in_map}, off, body).CellOf({0.0, 0.0}), std::nullopt);
}

// A submap (5 cm) of the first `scans` scans of `path`, at their true poses.
internal::ProbabilityGrid SubmapOfScans(const std::vector<synthetic::Segment>& world,
                                        const std::vector<core::Pose2>& path, int scans,
                                        std::mt19937& rng) {
  internal::ProbabilityGrid grid(0.05, 0.7, 0.4, 0.12, 0.97, 0.5f);
  for (int k = 0; k < scans; ++k) {
    const auto s = CastScan(world, path[static_cast<std::size_t>(k)], 0.01, rng, 0);
    const auto m = ProjectScan(s, path[static_cast<std::size_t>(k)], 30, 30);
    grid.Insert(m.origin, m.hits, m.clears);
  }
  return grid;
}

// A submap from a few scans at the true poses; a perturbed scan is found again.
TEST(ScanMatching, CorrelativeAndCeresRecoverAnOffset) {
  std::mt19937 rng(2);
  const auto world = World();
  const auto path = Path(1);
  const internal::ProbabilityGrid grid = SubmapOfScans(world, path, 30, rng);
  const core::Pose2 truth = path[32];
  const auto scan = CastScan(world, truth, 0.01, rng, 0);
  std::vector<Eigen::Vector2d> points;
  for (const auto& p : scan.Points()) points.push_back(p);
  const core::Pose2 guess(truth.x() + 0.09, truth.y() - 0.07, truth.theta() + 0.04);
  const auto coarse = internal::CorrelativeSearch(grid, points, guess, 0.15, 0.09);
  // The likelihood-field refinement, weakly tied to the correlative result (the stage's default).
  const core::Pose2 fine =
      internal::RefineWithCeres(grid, points, coarse.pose, {1.0, 0.1, 0.1, 0.3}).pose;
  EXPECT_LT((fine.translation() - truth.translation()).norm(), 0.015);
  EXPECT_LT(std::abs(fine.theta() - truth.theta()), 0.003);
  EXPECT_GT(internal::Score(grid, points, fine, 0.5f), internal::Score(grid, points, guess, 0.5f));

  internal::BranchAndBoundMatcher bnb(grid, 6, 0.1f);
  const core::Pose2 far(truth.x() - 1.2, truth.y() + 0.8, truth.theta() - 0.2);
  const auto found = bnb.Search(points, far, 2.0, 0.3, 0.5);
  EXPECT_GT(found.score, 0.5);
  EXPECT_LT((found.pose.translation() - truth.translation()).norm(), 0.08);
  EXPECT_LT(std::abs(found.pose.theta() - truth.theta()), 0.01);
}

// The correlative search reads its candidates' cells from a crop of the grid copied once; with
// no room for a crop it reads the grid itself. Both give the same pose and score to the bit, for
// scans inside the submap and for one whose returns reach beyond it, where cells read unknown.
TEST(ScanMatching, CorrelativeSearchFromACropIsTheSameSearch) {
  std::mt19937 rng(3);
  const auto world = World();
  const auto path = Path(1);
  const internal::ProbabilityGrid grid = SubmapOfScans(world, path, 20, rng);
  for (const int k : {24, 60}) {  // near the submap's scans, and half a lap on
    const core::Pose2 truth = path[static_cast<std::size_t>(k)];
    std::vector<Eigen::Vector2d> points;
    for (const auto& p : CastScan(world, truth, 0.01, rng, 0).Points()) points.push_back(p);
    points.emplace_back(12.0, -9.0);  // a stray return beyond the submap
    const core::Pose2 guess(truth.x() + 0.06, truth.y() - 0.08, truth.theta() - 0.03);
    const auto cropped = internal::CorrelativeSearch(grid, points, guess, 0.15, 0.09);
    const auto direct = internal::CorrelativeSearch(grid, points, guess, 0.15, 0.09, 0);
    EXPECT_EQ(cropped.score, direct.score) << "scan " << k;
    EXPECT_EQ(cropped.pose.x(), direct.pose.x());
    EXPECT_EQ(cropped.pose.y(), direct.pose.y());
    EXPECT_EQ(cropped.pose.theta(), direct.pose.theta());
    EXPECT_GT(cropped.score, internal::Score(grid, points, guess, 0.5f));
  }
}

// The capped distance field from stamps is OpenCV's exact transform to the bit: on a submap's
// walls, on a grid of scattered hits (a quarter of its cells occupied), and on
// a crop reaching past the grid; and it reads what the geometry says.
TEST(ScanMatching, StampedDistanceFieldIsTheTransform) {
  std::mt19937 rng(4);
  const auto world = World();
  const auto path = Path(1);
  const internal::ProbabilityGrid walls = SubmapOfScans(world, path, 20, rng);
  internal::ProbabilityGrid scattered(0.05, 0.7, 0.4, 0.12, 0.97, 0.5f);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  std::vector<Eigen::Vector2d> hits;
  for (int i = 0; i < 2000; ++i) hits.emplace_back(u(rng), u(rng));
  for (int pass = 0; pass < 3; ++pass) scattered.Insert({2.0, 2.0}, hits, {});
  const std::vector<const internal::ProbabilityGrid*> grids = {&walls, &scattered};
  for (const internal::ProbabilityGrid* grid : grids) {
    const Eigen::Vector2i lo(-12, -7), hi(grid->width() + 9, grid->height() / 2);
    for (const double cap : {0.3, 0.12}) {
      const internal::DistanceCrop stamped(*grid, lo, hi, cap);
      const internal::DistanceCrop transformed(*grid, lo, hi, cap, true);
      ASSERT_EQ(stamped.d.size(), transformed.d.size());
      std::size_t zero = 0, capped = 0;
      for (std::size_t i = 0; i < stamped.d.size(); ++i) {
        ASSERT_EQ(stamped.d[i], transformed.d[i]) << "cell " << i << " cap " << cap;
        zero += stamped.d[i] == 0.0f;
        capped += stamped.d[i] == static_cast<float>(cap);
      }
      EXPECT_GT(zero, 100u);
      EXPECT_GT(capped, 100u);
    }
  }
  // One occupied cell: 3 cells along x and 3 along y from it, 5 cells (3-4-5) diagonally.
  internal::ProbabilityGrid lone(0.05, 0.7, 0.4, 0.12, 0.97, 0.5f);
  for (int pass = 0; pass < 3; ++pass) lone.Insert({0.0, 0.0}, {{1.025, 1.025}}, {});
  const Eigen::Vector2i c = lone.CellOf({1.025, 1.025});
  const internal::DistanceCrop field(lone, c - Eigen::Vector2i(8, 8), c + Eigen::Vector2i(8, 8),
                                     0.3);
  EXPECT_EQ(field.At(c.x(), c.y()), 0.0f);
  EXPECT_FLOAT_EQ(field.At(c.x() + 3, c.y()), 0.15f);
  EXPECT_FLOAT_EQ(field.At(c.x() - 3, c.y() + 4), 0.25f);
  EXPECT_FLOAT_EQ(field.At(c.x() + 7, c.y()), 0.3f);   // beyond the cap
  EXPECT_FLOAT_EQ(field.At(c.x() + 40, c.y()), 0.3f);  // outside the crop
}

// Scans at the true poses of one lap, a graph whose vertices are off by centimetres and whose
// consecutive edges are noisy: the pairs bring the poses back to the truth.
TEST(PairRefinement, RecoversPerturbedPoses) {
  std::mt19937 rng(5);
  const auto world = World();
  const auto path = Path(1);
  std::normal_distribution<double> xy(0.0, 0.03), th(0.0, 0.01);
  core::PoseGraph2 graph;
  std::vector<std::vector<Eigen::Vector2d>> points;
  for (std::size_t k = 0; k < path.size(); k += 2) {
    const int id = static_cast<int>(k);
    const core::LaserScan s = CastScan(world, path[k], 0.01, rng, 0.1 * k);
    points.resize(k + 1);
    for (const auto& p : s.Points()) points[k].push_back(p);
    graph.vertices[id] = path[k] * core::Pose2(xy(rng), xy(rng), th(rng));
    if (k > 0) {
      const core::Pose2 truth = path[k - 2].Inverse() * path[k];
      graph.edges.push_back({id - 2, id, truth * core::Pose2(xy(rng), xy(rng), th(rng)),
                             Eigen::Vector3d(2500, 2500, 40000).asDiagonal()});
    }
  }
  graph.vertices[0] = path[0];
  graph.fixed = {0};
  PairRefineOptions options;
  options.rounds = 2;
  const internal::PairRefineResult r =
      internal::RefineByScanPairs(graph, points, nullptr, nullptr, {}, options, 2);
  EXPECT_GT(r.pairs, graph.vertices.size() * 5);
  double before = 0, after = 0;
  for (const auto& [id, pose] : graph.vertices) {
    const auto& truth = path[static_cast<std::size_t>(id)];
    before += (pose.translation() - truth.translation()).norm();
    after += (r.graph.vertices.at(id).translation() - truth.translation()).norm();
  }
  before /= graph.vertices.size();
  after /= graph.vertices.size();
  // Measured: 3.6 cm mean before, 0.41 cm after.
  EXPECT_GT(before, 0.03);
  EXPECT_LT(after, 0.01) << "before: " << before;
  // The same result whatever the thread count.
  const auto one = internal::RefineByScanPairs(graph, points, nullptr, nullptr, {}, options, 1);
  for (const auto& [id, pose] : one.graph.vertices) {
    EXPECT_EQ(pose.x(), r.graph.vertices.at(id).x());
    EXPECT_EQ(pose.theta(), r.graph.vertices.at(id).theta());
  }
}

// Scans along `path` in a featureless 3 m corridor and the graph of odometry 5 % long (no heading
// drift, seed 4) between them, each step weighted by `step_information`.
struct CorridorDrive {
  core::PoseGraph2 graph;
  std::vector<std::vector<Eigen::Vector2d>> points;
  // From the first vertex to the last, along the corridor.
  double Length(const core::PoseGraph2& g) const {
    return g.vertices.at(static_cast<int>(points.size()) - 1).x() - g.vertices.at(0).x();
  }
  // The odometry's distance driven, its steps' lengths summed: what the corridor's length comes
  // to once the steps' headings are right (the odometry's heading noise zigzags its path, and
  // a zigzag is shorter from end to end).
  double Driven() const {
    double sum = 0.0;
    for (const core::Edge2& e : graph.edges) sum += e.T_from_to.translation().norm();
    return sum;
  }
};
CorridorDrive DriveCorridor(const std::vector<core::Pose2>& path, std::uint32_t seed,
                            const Eigen::Matrix3d& step_information) {
  std::mt19937 rng(seed);
  const auto world = synthetic::Corridor(200.0, 3.0);
  OdometryNoise noise;
  noise.heading_drift = 0.0;
  noise.seed = 4;
  const auto odom = NoisyOdometry(path, noise);
  CorridorDrive d;
  d.points.resize(path.size());
  for (std::size_t k = 0; k < path.size(); ++k) {
    const int id = static_cast<int>(k);
    for (const auto& p : CastScan(world, path[k], 0.01, rng, 0.25 * k).Points()) {
      d.points[k].push_back(p);
    }
    d.graph.vertices[id] = odom[k];
    if (k > 0) {
      d.graph.edges.push_back({id - 1, id, odom[k - 1].Inverse() * odom[k], step_information});
    }
  }
  d.graph.fixed = {0};
  return d;
}

// A featureless corridor driven 20 m from odometry 5 % long: a scan pair pins nothing along it,
// so the refined graph keeps the odometry's distance driven there. Kept in full, the pairs' slide
// to where the two scans' returns line up (where they were taken from the same place) shrank it.
TEST(PairRefinement, PairsDoNotShrinkAFeaturelessCorridor) {
  std::vector<core::Pose2> path;
  for (int k = 0; k <= 80; ++k) path.emplace_back(60.0 + 0.25 * k, 0.2, 0.0);
  // The motion model's along-step uncertainty, 10 % of 0.25 m + 1 cm.
  const CorridorDrive drive =
      DriveCorridor(path, 7, Eigen::Vector3d(816, 2500, 40000).asDiagonal());
  const core::PoseGraph2& graph = drive.graph;
  const std::vector<std::vector<Eigen::Vector2d>>& points = drive.points;
  auto length = [&](const core::PoseGraph2& g) { return drive.Length(g); };
  const double driven = drive.Driven();  // 21 m for 20 m
  // The defaults: normals grown along the walls, pairs kept (and ICP stepping) only in what they
  // pin. Measured 21.078 m for 21.073 m driven.
  const internal::PairRefineResult refined =
      internal::RefineByScanPairs(graph, points, nullptr, nullptr, {}, {}, 2);
  EXPECT_GT(refined.pairs, path.size() * 5);
  EXPECT_NEAR(length(refined.graph), driven, 0.05);
  // Across and heading: as the truth.
  for (const auto& [id, pose] : refined.graph.vertices) {
    EXPECT_NEAR(pose.y(), 0.2, 0.05);
    EXPECT_NEAR(pose.theta(), 0.0, 0.005);
  }
  // Normals from a return and its 4 nearest, the pairs kept in full: the range noise tilts them,
  // and the pairs shrank the corridor (measured 20.663 m).
  PairRefineOptions options;
  options.normal_grow_rms = 0.0;
  options.min_evidence_returns = 0.0;
  const internal::PairRefineResult all =
      internal::RefineByScanPairs(graph, points, nullptr, nullptr, {}, options, 2);
  EXPECT_LT(length(all.graph), driven - 0.3)
      << "driven " << driven << ", refined " << length(all.graph);
  // Grown along the walls while their points stay within 2 cm of a line, the normals average the
  // noise out, and every pair kept in full no longer shrinks the corridor by much (21.033 m).
  options.normal_grow_rms = 0.02;
  const internal::PairRefineResult grown =
      internal::RefineByScanPairs(graph, points, nullptr, nullptr, {}, options, 2);
  EXPECT_NEAR(length(grown.graph), driven, 0.05);
}

// The same corridor with the scanner turned 0.7 rad to the left at every other scan: a pair
// between a straight and a turned scan pins the corridor's width and heading, which in the turned
// scan's own frame (where the pose graph's residual lies) is neither its x nor its y. ICP's
// information is about the pose in the straight scan's frame: taken as it is into the turned
// one's, or its square root taken from its diagonal, it pinned part of the corridor's length at
// the pairs' slide toward standing still, and the refined corridor came out shorter. With normals
// grown along the walls, ICP stepping in every direction slid along the corridor as far as the
// returns' sampling led it: a third of the pairs went past the correction limit and the rest
// shrank the corridor by 1.3 m.
// The odometry's heading noise (2 % of the 0.7 rad turns) zigzags its path, 20.90 m from end to
// end for 21.06 m driven; the pairs straighten it.
TEST(PairRefinement, PairsAtAnAngleDoNotShrinkAFeaturelessCorridor) {
  std::vector<core::Pose2> path;
  for (int k = 0; k <= 80; ++k) path.emplace_back(60.0 + 0.25 * k, 0.2, k % 2 == 0 ? 0.0 : 0.7);
  // The motion model's uncertainty of a 0.25 m step, 10 % + 1 cm, in either direction (the steps
  // are not along either scan's x).
  const CorridorDrive drive = DriveCorridor(path, 8, Eigen::Vector3d(816, 816, 40000).asDiagonal());
  const core::PoseGraph2& graph = drive.graph;
  const std::vector<std::vector<Eigen::Vector2d>>& points = drive.points;
  const double driven = drive.Driven();
  const internal::PairRefineResult refined =
      internal::RefineByScanPairs(graph, points, nullptr, nullptr, {}, {}, 2);
  EXPECT_GT(refined.pairs, path.size() * 5);
  EXPECT_NEAR(drive.Length(refined.graph), driven, 0.05) << "driven " << driven;
  for (const auto& [id, pose] : refined.graph.vertices) {
    EXPECT_NEAR(pose.y(), 0.2, 0.05) << id;
    EXPECT_NEAR(pose.theta(), path[static_cast<std::size_t>(id)].theta(), 0.005) << id;
  }
}

// Two scans facing opposite ways 1.75 m apart in a featureless 3 m corridor (a 180-degree scanner,
// 1 cm range noise): of what the second sees, more than half lies behind the first scanner. ICP
// from the true relative pose, over 40 noise seeds. Matched only where the first scan could have
// seen them, the pair's heading errs by what 1.75 m of shared wall allows (measured 0.108 degrees
// RMS); matched to the first scan's last returns before its field of view ends, every return
// behind it pulls toward those few returns' noise (0.191 degrees; on the simulated 160 m corridor
// up to 1.4 degrees, docs/maps.md).
TEST(PairRefinement, MatchesOnlyWhatTheOtherScanCouldSee) {
  const auto world = synthetic::Corridor(200.0, 3.0);
  const core::Pose2 a(100.0, 0.0, 0.0), b(101.75, 0.0, M_PI);
  constexpr int kSeeds = 40;
  double visible_sq = 0.0, all_sq = 0.0;
  for (std::uint32_t seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937 rng(seed);
    core::PoseGraph2 graph;
    std::vector<std::vector<Eigen::Vector2d>> points(2);
    for (const auto& p : CastScan(world, a, 0.01, rng, 0.0).Points()) points[0].push_back(p);
    for (const auto& p : CastScan(world, b, 0.01, rng, 0.1).Points()) points[1].push_back(p);
    graph.vertices[0] = a;
    graph.vertices[1] = b;
    graph.fixed = {0};
    graph.edges.push_back({0, 1, a.Inverse() * b, Eigen::Vector3d(1, 1, 1).asDiagonal()});
    // The heading error of the pair's ICP edge (the input's edge is the weak one).
    auto heading_error = [&](const PairRefineOptions& options) {
      const internal::PairRefineResult r =
          internal::RefineByScanPairs(graph, points, nullptr, nullptr, {}, options, 1);
      double error = -1.0;
      for (const core::Edge2& e : r.graph.edges) {
        if (e.information(2, 2) <= 1.0) continue;
        error = std::abs(core::NormalizeAngle(e.T_from_to.theta() - (a.Inverse() * b).theta()));
      }
      return error;
    };
    PairRefineOptions options;
    const double visible = heading_error(options);
    options.visible_only = false;
    const double all = heading_error(options);
    ASSERT_GE(visible, 0.0) << "seed " << seed << ": no pair";
    ASSERT_GE(all, 0.0) << "seed " << seed << ": no pair with every return matched";
    visible_sq += visible * visible;
    all_sq += all * all;
  }
  const double visible_rms = std::sqrt(visible_sq / kSeeds) * 180.0 / M_PI;
  const double all_rms = std::sqrt(all_sq / kSeeds) * 180.0 / M_PI;
  EXPECT_LT(visible_rms, 0.13);
  EXPECT_GT(all_rms, 1.5 * visible_rms) << "visible only " << visible_rms << " deg";
}

// Two laps with drifting odometry: the front end and the loops keep the relative error small,
// and the pairwise refinement lowers it further.
TEST(LaserSlam, ClosesLoopsOnASyntheticHall) {
  std::mt19937 rng(3);
  const auto world = World();
  const auto path = Path(2);
  const std::vector<core::LaserScan> scans = CastAlong(world, path, rng, 0.1);
  OdometryNoise noise;
  noise.seed = 4;
  const auto odom = NoisyOdometry(path, noise);
  SlamOptions unrefined;
  unrefined.refine.enabled = false;
  struct Error {
    double worst = 0, mean = 0;
  };
  // Position error in the map frame of the first scan.
  auto error = [&](const std::vector<core::Pose2>& poses, const core::Pose2& first) {
    Error e;
    int count = 0;
    for (std::size_t k = 50; k < path.size(); k += 7) {
      const core::Pose2 t = path[0].Inverse() * path[k];
      const double d = (t.translation() - (first.Inverse() * poses[k]).translation()).norm();
      e.worst = std::max(e.worst, d);
      e.mean += d;
      ++count;
    }
    e.mean /= count;
    return e;
  };
  const SlamResult r = RunLaserSlam(scans, &odom);
  const SlamResult u = RunLaserSlam(scans, &odom, unrefined);
  // The odometry (2 % white noise a step) is better than the motion model's 10 % a metre: the
  // refinement finds that from the calibrated odometry's residuals and tightens the model
  // (measured 0.150 of it).
  EXPECT_TRUE(r.stats.odometry_calibrated);
  EXPECT_LT(r.stats.odometry_noise_share, 0.5);
  EXPECT_GE(r.stats.odometry_noise_share, 0.1);
  ASSERT_EQ(r.poses.size(), path.size());
  ASSERT_EQ(u.poses.size(), path.size());
  EXPECT_GT(r.stats.loops, 5u);
  EXPECT_FALSE(r.stats.fused);  // front_end.fuse: auto; a hall is no corridor
  EXPECT_GT(r.stats.refine_pairs, path.size());
  EXPECT_EQ(u.stats.refine_pairs, 0u);
  const Error slam = error(r.poses, core::Pose2()), loops_only = error(u.poses, core::Pose2());
  const Error odometry = error(odom, odom[0]);
  // Measured: refined 0.041 m worst / 0.009 m mean, loops only 0.097 / 0.049, odometry metres.
  EXPECT_LT(loops_only.worst, 0.15) << "odometry alone: " << odometry.worst;
  EXPECT_LT(slam.worst, 0.08);
  EXPECT_LT(slam.mean, 0.6 * loops_only.mean);
  EXPECT_GT(odometry.worst, 1.0);

  // The degeneracy-aware front end on the same hall: a room, not a corridor, so no direction is
  // degenerate for long, every scan is carried by a match or the prediction, and the map is as
  // good.
  SlamOptions fused;
  fused.front_end.fuse = "true";
  const SlamResult f = RunLaserSlam(scans, &odom, fused);
  ASSERT_EQ(f.poses.size(), path.size());
  EXPECT_EQ(f.stats.scans_matched + f.stats.scans_degenerate + f.stats.scans_odometry +
                f.stats.scans_unmatched,
            path.size() - 1);
  EXPECT_GT(f.stats.scans_matched, path.size() / 2);
  EXPECT_GT(f.stats.loops, 5u);
  const Error fused_error = error(f.poses, core::Pose2());
  EXPECT_LT(fused_error.worst, 0.08) << "mean " << fused_error.mean;
}

// A dense log (the hall's lap at 3.3 cm a scan): match_nodes_only: auto matches only the scans
// that will be nodes (a node every 0.1 m, so a third of them) and the map is as good as
// with every scan matched; on the 0.1 m log every scan is a node and auto changes nothing.
TEST(LaserSlam, MatchesOnlyTheNodesOfADenseLog) {
  std::mt19937 rng(5);
  const auto world = World();
  const auto sparse = Path(1);
  std::vector<core::Pose2> path;
  for (std::size_t k = 0; k + 1 < sparse.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double f = i / 3.0;
      const Eigen::Vector2d t = (1 - f) * sparse[k].translation() + f * sparse[k + 1].translation();
      const double turn = core::NormalizeAngle(sparse[k + 1].theta() - sparse[k].theta());
      path.emplace_back(t.x(), t.y(), sparse[k].theta() + f * turn);
    }
  }
  const std::vector<core::LaserScan> scans = CastAlong(world, path, rng, 0.03);
  OdometryNoise noise;
  noise.seed = 6;
  const auto odom = NoisyOdometry(path, noise);
  const SlamOptions o;
  SlamOptions every = o;
  every.match_nodes_only = "false";
  const SlamResult a = RunLaserSlam(scans, &odom, o);
  const SlamResult e = RunLaserSlam(scans, &odom, every);
  ASSERT_EQ(SlamOptions{}.match_nodes_only, "auto");
  EXPECT_TRUE(a.stats.matched_nodes_only);
  EXPECT_FALSE(e.stats.matched_nodes_only);
  EXPECT_LT(2 * a.stats.odometry_nodes, scans.size());
  EXPECT_GT(a.stats.scans_unmatched, scans.size() / 2);
  EXPECT_EQ(e.stats.scans_unmatched, 0u);
  EXPECT_EQ(e.stats.odometry_nodes, static_cast<std::size_t>(-1));  // counted only for auto
  auto worst = [&](const SlamResult& r) {
    double w = 0;
    for (std::size_t k = 0; k < path.size(); k += 7) {
      const core::Pose2 t = path[0].Inverse() * path[k];
      w = std::max(w, (t.translation() - r.poses[k].translation()).norm());
    }
    return w;
  };
  // Measured: 0.114 m worst matching only the nodes, 0.115 m matching every scan (from the first
  // scan's frame, unaligned: the start's heading error swings the far side of the lap).
  EXPECT_LT(worst(a), 0.2);
  EXPECT_LT(worst(a), 1.2 * worst(e));

  const std::vector<core::LaserScan> sparse_scans = CastAlong(world, sparse, rng, 0.1);
  const auto sparse_odom = NoisyOdometry(sparse, noise);
  const SlamResult s = RunLaserSlam(sparse_scans, &sparse_odom, o);
  const SlamResult se = RunLaserSlam(sparse_scans, &sparse_odom, every);
  EXPECT_FALSE(s.stats.matched_nodes_only);
  ASSERT_EQ(s.poses.size(), se.poses.size());
  for (std::size_t k = 0; k < s.poses.size(); ++k) {
    EXPECT_EQ(s.poses[k].translation(), se.poses[k].translation());
  }
  // Without odometry there is nothing to carry the unmatched scans: every scan is matched.
  const std::vector<core::LaserScan> start(scans.begin(), scans.begin() + 100);
  const SlamResult no_odometry = RunLaserSlam(start, nullptr, o);
  EXPECT_FALSE(no_odometry.stats.matched_nodes_only);
  EXPECT_EQ(no_odometry.stats.scans_unmatched, 0u);
  SlamOptions bad;
  bad.match_nodes_only = "yes";
  EXPECT_THROW(RunLaserSlam(scans, &odom, bad), std::invalid_argument);
}

}  // namespace
}  // namespace headway::laser
