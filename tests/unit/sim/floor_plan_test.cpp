// Floor plans for laser SLAM: the corridor's size and niches, a path that stays in the free
// space, identical branches, invalid options.
#include "headway/sim/floor_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "headway/core/pose.hpp"
#include "headway/sim/map_laser.hpp"

namespace headway::sim {
namespace {

bool FreeAt(const core::OccupancyGrid& map, double x, double y) {
  const auto c = map.CellOf({x, y});
  return c && map.at(c->x(), c->y()) == 0;
}

TEST(FloorPlan, CorridorHasItsSizeNichesAndAPathInside) {
  FloorPlanOptions o = FloorPlanPreset("corridor");
  o.length = 100.0;
  o.passes = 2;
  const FloorPlan plan = MakeFloorPlan(o);
  // Free across the corridor's width, rock beyond it (away from niches: test 1 m in).
  EXPECT_TRUE(FreeAt(plan.map, 1.0, 1.4));
  EXPECT_TRUE(FreeAt(plan.map, 1.0, -1.4));
  EXPECT_FALSE(FreeAt(plan.map, 1.0, 1.6));
  EXPECT_TRUE(FreeAt(plan.map, -1.4, 0.0));   // the ends reach w / 2 past the centre line
  EXPECT_FALSE(FreeAt(plan.map, -1.6, 0.0));  // the dead end
  // Niches: free cells 0.3 m beyond a wall somewhere along it, between spacing limits.
  int niches = 0;
  bool in = false;
  for (double x = 0.0; x <= 100.0; x += 0.05) {
    const bool here = FreeAt(plan.map, x, 1.8) || FreeAt(plan.map, x, -1.8);
    if (here && !in) ++niches;
    in = here;
  }
  EXPECT_GE(niches, 2);
  EXPECT_LE(niches, 5);
  // The path: there and back twice along the centre line, inside the free space, 0.25 m steps.
  const auto& poses = plan.path.poses();
  ASSERT_GT(poses.size(), 700u);
  double max_step = 0.0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Eigen::Vector3d p = poses[k].pose.translation();
    EXPECT_TRUE(FreeAt(plan.map, p.x(), p.y())) << "pose " << k;
    if (k > 0) {
      max_step = std::max(max_step, (p - poses[k - 1].pose.translation()).norm());
      EXPECT_GT(poses[k].stamp, poses[k - 1].stamp);
    }
  }
  EXPECT_LE(max_step, o.step + 1e-9);
  EXPECT_NEAR(plan.path.Length(), 2 * 2 * (100.0 - 3.0), 1e-6);
}

TEST(FloorPlan, BranchesLookTheSame) {
  const FloorPlan plan = MakeFloorPlan(FloorPlanPreset("branches"));
  // The branches run 2.5 m either side of the trunk's line; their niches mirror each other.
  const double s = 2.5;
  int mirrored = 0, niches = 0;
  for (double x = 20.0; x <= 80.0; x += 0.05) {
    const bool top = FreeAt(plan.map, x, s + 1.8), bottom = FreeAt(plan.map, x, -s - 1.8);
    niches += top;
    mirrored += top && bottom;
    EXPECT_EQ(top, bottom) << "at x = " << x;
  }
  EXPECT_GT(niches, 0);
  EXPECT_EQ(mirrored, niches);
  EXPECT_FALSE(FreeAt(plan.map, 50.0, 0.0));  // rock between the branches
}

TEST(FloorPlan, RingIsClosedAndScansSeeItsWalls) {
  const FloorPlan plan = MakeFloorPlan(FloorPlanPreset("ring"));
  EXPECT_TRUE(FreeAt(plan.map, 30.0, 0.0));
  EXPECT_TRUE(FreeAt(plan.map, 60.0, 30.0));
  EXPECT_FALSE(FreeAt(plan.map, 30.0, 30.0));  // the block inside
  const auto& poses = plan.path.poses();
  EXPECT_LT((poses.front().pose.translation() - poses.back().pose.translation()).norm(), 1e-9);
  MapLaserOptions laser;
  const auto scans = SimulateScansInMap(plan.map, plan.path, laser);
  ASSERT_EQ(scans.size(), poses.size());
  // Across a 3 m corridor the beams at +-90 degrees return at 1.5 m.
  const auto& scan = scans[10];
  EXPECT_NEAR(scan.ranges.front(), 1.5, 0.06);
  EXPECT_NEAR(scan.ranges.back(), 1.5, 0.06);
}

TEST(FloorPlan, InvalidOptionsAreRefused) {
  FloorPlanOptions o;
  o.layout = "maze";
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("layout"), std::string::npos);
  EXPECT_THROW(MakeFloorPlan(o), std::invalid_argument);
  EXPECT_THROW(FloorPlanPreset("maze"), std::invalid_argument);
  o = FloorPlanOptions();
  o.length = 5.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = FloorPlanOptions();
  o.niche_spacing_max = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace headway::sim
