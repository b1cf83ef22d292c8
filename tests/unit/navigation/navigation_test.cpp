#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "headway/navigation/closed_loop.hpp"
#include "headway/navigation/costmap.hpp"
#include "headway/navigation/global_planner.hpp"
#include "test_helpers.hpp"

namespace headway::navigation {
namespace {

TEST(Costmap, FootprintRadii) {
  EXPECT_DOUBLE_EQ(InscribedRadius(DefaultFootprint()), 1.25);
  EXPECT_DOUBLE_EQ(CircumscribedRadius(DefaultFootprint()), std::hypot(1.25, 4.5));
}

TEST(Costmap, InflationEqualsCostmap2dFormulaCellForCell) {
  // 30 x 30 cells of 0.1 m: two lethal cells, an unknown block, free elsewhere.
  core::OccupancyGrid map(30, 30, 0.1, {0, 0}, 0);
  map.at(10, 10) = 100;
  map.at(20, 14) = 100;
  for (int y = 0; y < 6; ++y)
    for (int x = 24; x < 30; ++x) map.at(x, y) = core::kUnknownOccupancy;
  map.at(11, 11) = core::kUnknownOccupancy;  // unknown next to a lethal cell
  CostmapOptions o;
  o.footprint = {{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}};  // inscribed 0.3 m
  o.inflation_radius = 0.8;
  o.cost_scaling = 5.0;
  const core::CostGrid g = BuildCostmap(map, {}, 0.0, o);
  const int cells_radius = 8;
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 30; ++x) {
      const std::uint8_t got = g.at(x, y);
      double d = 1e9;  // cells, to the nearest lethal cell
      for (auto [lx, ly] : {std::pair{10, 10}, std::pair{20, 14}})
        d = std::min(d, std::hypot(x - lx, y - ly));
      const bool unknown = map.at(x, y) == core::kUnknownOccupancy;
      std::uint8_t want = unknown ? kUnknown : kFree;
      if (d == 0) {
        want = kLethal;
      } else if (d <= cells_radius) {
        std::uint8_t c;
        if (d * 0.1 <= 0.3) {
          c = kInscribed;
        } else {
          c = static_cast<std::uint8_t>(252.0 * std::exp(-5.0 * (d * 0.1 - 0.3)));
        }
        want = unknown ? (c >= kInscribed ? c : kUnknown) : std::max(want, c);
      }
      ASSERT_EQ(got, want) << "cell " << x << ", " << y << " d " << d;
    }
  }
  EXPECT_EQ(g.at(11, 11), kInscribed);  // unknown within the inscribed radius
  EXPECT_EQ(g.at(27, 2), kUnknown);
  EXPECT_EQ(InflatedCost(0.0, 0.3, 5.0), kLethal);
  EXPECT_EQ(InflatedCost(0.3, 0.3, 5.0), kInscribed);
  EXPECT_EQ(InflatedCost(0.4, 0.3, 5.0), static_cast<std::uint8_t>(252 * std::exp(-0.5)));
}

TEST(Costmap, ObstaclesAppearAndMove) {
  core::OccupancyGrid map(100, 100, 0.1, {0, 0}, 0);
  core::Obstacle ob;
  ob.radius = 0.3;
  ob.position = {2.0, 5.0};
  ob.appear = 3.0;
  ob.vanish = 10.0;
  ob.velocity = {1.0, 0.0};
  core::CostGrid before(100, 100, 0.1, {0, 0}, 0), during = before, after = before;
  MarkObstacles({ob}, 2.9, before);
  MarkObstacles({ob}, 5.0, during);
  MarkObstacles({ob}, 10.0, after);
  auto lethal = [](const core::CostGrid& g) {
    int n = 0;
    for (auto v : g.data()) n += v == kLethal;
    return n;
  };
  EXPECT_EQ(lethal(before), 0);
  EXPECT_EQ(lethal(after), 0);
  EXPECT_GT(lethal(during), 20);
  EXPECT_EQ(during.at(40, 50), kLethal);  // moved 2 m to x = 4
  EXPECT_EQ(during.at(20, 50), kFree);
}

// Bellman-Ford over the same graph: the reference for Dijkstra's and A*'s optimal cost.
double BruteForceCost(const core::CostGrid& g, const Eigen::Vector2i& s, const Eigen::Vector2i& t,
                      const GlobalPlannerOptions& o) {
  const int w = g.width(), h = g.height();
  std::vector<double> d(static_cast<std::size_t>(w) * h, INFINITY);
  d[static_cast<std::size_t>(s.y()) * w + s.x()] = 0.0;
  for (int round = 0; round < w * h; ++round) {
    bool changed = false;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double dx = d[static_cast<std::size_t>(y) * w + x];
        if (!std::isfinite(dx)) continue;
        for (int ny = y - 1; ny <= y + 1; ++ny)
          for (int nx = x - 1; nx <= x + 1; ++nx) {
            if ((nx == x && ny == y) || !g.Contains(nx, ny)) continue;
            const double c = StepCost(g, {x, y}, {nx, ny}, o);
            double& dn = d[static_cast<std::size_t>(ny) * w + nx];
            if (dx + c < dn - 1e-12) dn = dx + c, changed = true;
          }
      }
    if (!changed) break;
  }
  return d[static_cast<std::size_t>(t.y()) * w + t.x()];
}

TEST(GlobalPlanner, DijkstraAndAStarAreOptimal) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    core::CostGrid g(14, 11, 0.1, {0, 0}, 0);
    std::uniform_int_distribution<int> cost(0, 255);
    for (auto& v : g.data()) {
      const int c = cost(rng);
      v = static_cast<std::uint8_t>(c < 170 ? c / 2 : c < 230 ? 254 : c < 245 ? 253 : c);
    }
    const Eigen::Vector2i s(0, 0), t(13, 10);
    g.at(0, 0) = g.at(13, 10) = 0;
    GlobalPlannerOptions o;
    const double truth = BruteForceCost(g, s, t, o);
    const auto dij = PlanCells(g, s, t, o);
    o.astar = true;
    const auto ast = PlanCells(g, s, t, o);
    ASSERT_EQ(dij.has_value(), std::isfinite(truth)) << trial;
    ASSERT_EQ(ast.has_value(), std::isfinite(truth)) << trial;
    if (!dij) continue;
    EXPECT_NEAR(dij->cost, truth, 1e-9) << trial;
    EXPECT_NEAR(ast->cost, truth, 1e-9) << trial;
    EXPECT_LE(ast->expanded, dij->expanded);
    for (const auto& c : dij->cells) EXPECT_LT(g.at(c.x(), c.y()), kInscribed);
  }
}

TEST(GlobalPlanner, NoPathThroughAWall) {
  core::CostGrid g(20, 20, 0.1, {0, 0}, 0);
  for (int y = 0; y < 20; ++y) g.at(10, y) = kLethal;
  EXPECT_FALSE(PlanCells(g, {2, 2}, {18, 18}, {}).has_value());
  g.at(10, 15) = 252;
  const auto p = PlanCells(g, {2, 2}, {18, 18}, {});
  ASSERT_TRUE(p.has_value());
  const auto poses = PathPoses(g, *p, {0.25, 0.25, 0}, {1.85, 1.85, 0}, {});
  EXPECT_NEAR(poses.front().x(), 0.25, 1e-12);
  EXPECT_NEAR(poses.back().y(), 1.85, 1e-12);
}

// An 8 m wide, 36 m long roadway; a disc appears on the path while the 2.5 m x 9 m machine
// drives: the gap beside it is 3.9 m.
TEST(LocalPlanner, AvoidsAnObstacleThatAppearsAndReachesTheGoal) {
  core::OccupancyGrid map(100, 400, 0.1, {-5.0, -2.0}, 0);
  for (int y = 0; y < 400; ++y) {
    for (int x = 0; x < 100; ++x) {
      if (x < 10 || x >= 90 || y < 5 || y >= 395) map.at(x, y) = 100;  // walls 8 m apart
    }
  }
  CostmapOptions cm;
  const core::CostGrid costs = BuildCostmap(map, {}, 0.0, cm);
  const Eigen::Vector3d start(0.0, 4.0, 0.0), goal(0.0, 32.0, 0.0);
  const auto cell = [&](const Eigen::Vector3d& p) { return *costs.CellOf(p.head<2>()); };
  const auto cells = PlanCells(costs, cell(start), cell(goal), {});
  ASSERT_TRUE(cells.has_value());
  const auto path = PathPoses(costs, *cells, start, goal, {});
  core::Obstacle ob;
  ob.radius = 0.4;
  ob.position = {0.3, 18.0};
  ob.appear = 8.0;
  LocalPlannerOptions o;
  o.max_time = 300.0;
  const LocalRun run = RunLocalPlanner(map, {ob}, path, cm, o);
  ASSERT_TRUE(run.reached) << "stopped at " << run.steps.back().pose.transpose();
  double min_clearance = 1e9, max_v = 0, max_a = 0, max_w = 0, max_wa = 0, deviation = 0;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const auto& s = run.steps[i];
    min_clearance = std::min(min_clearance, s.clearance);
    max_v = std::max(max_v, s.v);
    max_w = std::max(max_w, std::abs(s.omega));
    deviation = std::max(deviation, std::abs(s.pose.x()));
    if (i > 0) {
      max_a = std::max(max_a, std::abs(s.v - run.steps[i - 1].v) / o.control_period);
      max_wa = std::max(max_wa, std::abs(s.omega - run.steps[i - 1].omega) / o.control_period);
    }
  }
  EXPECT_GE(min_clearance, o.min_clearance);
  EXPECT_LE(max_v, o.max_velocity + 1e-9);
  EXPECT_LE(max_w, o.max_angular_velocity + 1e-9);
  EXPECT_LE(max_a, o.max_acceleration + 1e-9);
  EXPECT_LE(max_wa, o.max_angular_acceleration + 1e-9);
  EXPECT_NEAR(run.steps.back().v, 0.0, 1e-9);
  EXPECT_GT(deviation, 0.5);  // it went around the obstacle
}

}  // namespace
}  // namespace headway::navigation
