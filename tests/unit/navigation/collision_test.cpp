// The exact footprint checker and the closed-loop rules that make collision impossible: an
// obstacle never appears inside the machine or within its braking distance, a person holds
// rather than walk into it, the executor never runs an overlapping step, and a closed roadway
// ends `blocked` with the time and place.

#include "headway/navigation/collision.hpp"

#include <gtest/gtest.h>

#include "headway/navigation/closed_loop.hpp"
#include "headway/navigation/costmap.hpp"
#include "headway/navigation/global_planner.hpp"
#include "headway/sim/navigation_scenario.hpp"

namespace headway::navigation {
namespace {

Polygon Square(double cx, double cy, double half) {
  return {{cx - half, cy - half},
          {cx + half, cy - half},
          {cx + half, cy + half},
          {cx - half, cy + half}};
}

TEST(PolygonDistance, ApartTouchingOverlappingContained) {
  EXPECT_NEAR(PolygonDistance(Square(0, 0, 1), Square(3, 0, 1)), 1.0, 1e-12);
  EXPECT_NEAR(PolygonDistance(Square(0, 0, 1), Square(3, 3, 1)), std::sqrt(2.0), 1e-12);
  EXPECT_LT(PolygonDistance(Square(0, 0, 1), Square(2, 0, 1)), 0.0);  // edges touch
  EXPECT_LT(PolygonDistance(Square(0, 0, 1), Square(1.5, 0, 1)), 0.0);
  EXPECT_NEAR(PolygonDistance(Square(0, 0, 1), Square(0.5, 0.5, 0.25)), -0.75, 1e-12);
  EXPECT_NEAR(PolygonDistance(Square(0, 0, 2), Square(0, 0, 0.5)), -1.5, 1e-12);  // inside
  // Crossing like a plus sign: no vertex inside the other, still an overlap.
  const Polygon bar{{-2, -0.1}, {2, -0.1}, {2, 0.1}, {-2, 0.1}};
  const Polygon post{{-0.1, -2}, {0.1, -2}, {0.1, 2}, {-0.1, 2}};
  EXPECT_LT(PolygonDistance(bar, post), 0.0);
}

// A 15 m x 30 m room of 5 cm cells (x from -10 m) with a wall along x = 3 m.
core::CostGrid Room() {
  core::CostGrid g(300, 600, 0.05, {-10.0, 0.0}, kFree);
  for (int y = 0; y < 600; ++y) {
    for (int x = 260; x < 264; ++x) g.at(x, y) = kLethal;  // x in [3.0, 3.2)
  }
  return g;
}

TEST(CollisionChecker, ExactDistanceToCellsAndObstacles) {
  const core::CostGrid g = Room();
  const CollisionChecker checker(g, DefaultFootprint());  // X +-1.25, Y +-4.5
  EXPECT_NEAR(checker.Clearance({0.0, 10.0, 0.0}, {}), 3.0 - 1.25, 1e-9);
  EXPECT_NEAR(checker.Clearance({1.5, 10.0, 0.0}, {}), 0.25, 1e-9);
  EXPECT_LT(checker.Clearance({1.8, 10.0, 0.0}, {}), 0.0);
  // Yaw pi/2: the machine lies across (yaw turns towards -X), its ends 4.5 m either side.
  EXPECT_LT(checker.Clearance({-1.0, 10.0, M_PI / 2}, {}), 0.0);
  EXPECT_NEAR(checker.Clearance({-2.0, 10.0, M_PI / 2}, {}), 0.5, 1e-9);
  EXPECT_NEAR(checker.Clearance({0.0, 10.0, 0.0}, {Square(-2.0, 10.0, 0.25)}), 0.5, 1e-9);
  // A thin obstacle between two poses 1 m apart: each end is clear, the sweep is not.
  const Polygon post = Square(0.0, 15.0, 0.02);
  EXPECT_GT(checker.Clearance({0.0, 10.0, 0.0}, {post}), 0.0);
  EXPECT_GT(checker.Clearance({0.0, 20.0, 0.0}, {post}), 0.0);
  EXPECT_LT(checker.SweptClearance({-2.0, 15.0, 0.0}, {2.0, 15.0, 0.0}, {post}), 0.0);
  // Off the map is no place for the machine.
  EXPECT_LT(checker.Clearance({0.0, 2.0, 0.0}, {}), 0.0);
}

// A straight roadway 5 m wide and 40 m long (walls at x = +-2.5), the global path on its midline.
struct Roadway {
  core::OccupancyGrid map{140, 840, 0.05, {-3.5, -1.0}, 100};
  std::vector<Eigen::Vector3d> path;
  CostmapOptions cm;
  Roadway() {
    for (int y = 20; y < 820; ++y)
      for (int x = 20; x < 120; ++x) map.at(x, y) = 0;
    const core::CostGrid costs = BuildCostmap(map, {}, 0.0, cm);
    const Eigen::Vector3d start(0, 6, 0), goal(0, 33, 0);
    path = PathPoses(
        costs, *PlanCells(costs, *costs.CellOf(start.head<2>()), *costs.CellOf(goal.head<2>()), {}),
        start, goal, {});
  }
};

double MinClearance(const LocalRun& run) {
  double m = 1e9;
  for (const auto& s : run.steps) m = std::min(m, s.clearance);
  return m;
}

TEST(ClosedLoop, AnObstacleNeverAppearsInsideTheMachine) {
  Roadway r;
  core::Obstacle box;  // scheduled at t = 0 on top of the machine's front
  box.polygon = Square(0, 0, 0.4);
  box.position = {0.0, 9.0};
  box.vanish = 1e9;
  LocalPlannerOptions o;
  o.max_time = 200.0;
  const LocalRun run = RunLocalPlanner(r.map, {box}, r.path, r.cm, o);
  EXPECT_EQ(run.deferred_obstacles, 1);
  EXPECT_GE(MinClearance(run), 0.0);
}

TEST(ClosedLoop, AClosedRoadwayEndsBlockedWithTimeAndPlace) {
  Roadway r;
  core::Obstacle wall;  // a 4.6 m barrier across the 5 m roadway at y = 22
  wall.polygon = {{-2.3, -0.3}, {2.3, -0.3}, {2.3, 0.3}, {-2.3, 0.3}};
  wall.position = {0.0, 22.0};
  LocalPlannerOptions o;
  o.stall_time = 20.0;
  const LocalRun run = RunLocalPlanner(r.map, {wall}, r.path, r.cm, o);
  EXPECT_EQ(run.outcome, LocalOutcome::kBlocked);
  EXPECT_FALSE(run.reached);
  EXPECT_GE(MinClearance(run), 0.0);
  EXPECT_EQ(run.emergency_stops, 0);
  // It stopped short of the barrier: the front (4.5 m ahead) before y = 21.7.
  EXPECT_LT(run.blocked_pose.y() + 4.5, 21.7);
  EXPECT_GT(run.blocked_pose.y() + 4.5, 21.7 - 3.0);
  EXPECT_GT(run.blocked_time, o.stall_time);
  EXPECT_NEAR(run.steps.back().v, 0.0, 1e-12);
}

TEST(ClosedLoop, APersonHoldsRatherThanWalkIntoTheMachine) {
  Roadway r;
  core::Obstacle person;  // walks across the roadway through where the machine will stand
  person.radius = 0.35;
  person.position = {-2.1, 16.0};
  person.velocity = {0.05, 0.0};
  person.vanish = 120.0;
  LocalPlannerOptions o;
  o.max_time = 300.0;
  const LocalRun run = RunLocalPlanner(r.map, {person}, r.path, r.cm, o);
  EXPECT_GE(MinClearance(run), 0.0);
  EXPECT_TRUE(run.reached);
}

// Regression on simulated roadways (sim/navigation_scenario.hpp): each mix of obstacles, seeded.
// Collision is never an outcome, and the clearance the planner keeps is met to within the
// clearance field's sampling (2 cm).
TEST(ClosedLoop, SeededScenariosNeverCollide) {
  const sim::NavigationScenarioOptions so;
  const CostmapOptions cm;
  LocalPlannerOptions o;
  o.max_time = 400.0;
  int reached = 0;
  for (int k = 0; k < 4; ++k) {
    const sim::NavigationScenario s = sim::MakeNavigationScenario(so, 1, k);
    const core::CostGrid costs = BuildCostmap(s.map, {}, 0.0, cm);
    const auto cells =
        PlanCells(costs, *costs.CellOf(s.start.head<2>()), *costs.CellOf(s.goal.head<2>()), {});
    ASSERT_TRUE(cells.has_value()) << s.name;
    const auto path = PathPoses(costs, *cells, s.start, s.goal, {});
    const LocalRun run = RunLocalPlanner(s.map, s.obstacles, path, cm, o);
    const core::CostGrid walls = StaticLayer(s.map, cm);
    const CollisionChecker audit(walls, cm.footprint);
    for (std::size_t i = 0; i < run.steps.size(); ++i) {
      ASSERT_GE(audit.Clearance(run.steps[i].pose, run.obstacle_outlines[i]), 0.0)
          << s.name << " at " << run.steps[i].t << " s";
    }
    EXPECT_GE(MinClearance(run), o.min_clearance - 0.02) << s.name;
    EXPECT_EQ(run.emergency_stops, 0) << s.name;
    const LocalRunStats st = Stats(run, o.control_period);
    EXPECT_LE(st.max_velocity, o.max_velocity + 1e-9);
    EXPECT_LE(st.max_angular_velocity, o.max_angular_velocity + 1e-9);
    EXPECT_LE(st.max_acceleration, o.max_acceleration + 1e-9);
    reached += run.reached;
  }
  // Scenarios 1 and 3 (a person and a driving shuttle car; a parked car and a pallet beside the
  // way) are passable and reached.
  EXPECT_GE(reached, 2);
}

}  // namespace
}  // namespace headway::navigation
