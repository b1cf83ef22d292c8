#include "headway/sim/map_laser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace headway::sim {
namespace {

// A 10 m x 8 m room at 0.05 m cells: occupied one-cell walls on its border (inner faces at
// x = 0.05 and 9.95 m, y = 0.05 and 7.95 m), a pillar whose faces are x in [6, 6.5], y in [3, 3.5],
// and an unknown patch at x in [2, 2.5), y in [6, 7.95).
core::OccupancyGrid Room() {
  core::OccupancyGrid map(200, 160, 0.05, Eigen::Vector2d(0.0, 0.0), 0);
  for (int x = 0; x < 200; ++x) map.at(x, 0) = map.at(x, 159) = 100;
  for (int y = 0; y < 160; ++y) map.at(0, y) = map.at(199, y) = 100;
  for (int x = 120; x < 130; ++x)
    for (int y = 60; y < 70; ++y) map.at(x, y) = 100;
  for (int x = 40; x < 50; ++x)
    for (int y = 120; y < 159; ++y) map.at(x, y) = core::kUnknownOccupancy;
  return map;
}

core::Trajectory At(double x, double y, double yaw) {
  core::Trajectory t;
  t.Add(1.0, core::Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
                         Eigen::Vector3d(x, y, 0.3)));
  return t;
}

TEST(MapLaser, BeamsEndOnTheFacesOfOccupiedCells) {
  MapLaserOptions o;
  o.noise = 0.0;
  o.beams = 360;
  o.fov = 360.0;  // beam i at -180 + i degrees: 0 backwards, 90 right, 180 forwards, 270 left
  const auto scans = SimulateScansInMap(Room(), At(3.0, 3.25, 0.0), o);
  ASSERT_EQ(scans.size(), 1u);
  const core::LaserScan& s = scans[0];
  EXPECT_DOUBLE_EQ(s.stamp, 1.0);
  ASSERT_TRUE(s.pose.has_value());
  EXPECT_NEAR(s.pose->x(), 3.0, 1e-12);
  EXPECT_NEAR(s.Angle(180), 0.0, 1e-12);
  EXPECT_NEAR(s.ranges[180], 3.0, 1e-5);  // forwards: the pillar's face at x = 6
  EXPECT_NEAR(s.ranges[0], 2.95, 1e-5);   // backwards: the wall's face at x = 0.05
  EXPECT_NEAR(s.ranges[90], 3.2, 1e-5);   // right: y = 0.05
  EXPECT_NEAR(s.ranges[270], 4.7, 1e-5);  // left: y = 7.95
  // 45 degrees to the right: the bottom wall's face at y = 0.05, 3.2 m down and 3.2 m along.
  EXPECT_NEAR(s.ranges[135], 3.2 * std::sqrt(2.0), 1e-5);
  // Through the unknown patch (free by default) to the wall behind it, or stopped at it.
  const auto up = SimulateScansInMap(Room(), At(2.25, 3.0, M_PI / 2), o)[0];
  EXPECT_NEAR(up.ranges[180], 4.95, 1e-5);
  o.unknown_blocks = true;
  EXPECT_NEAR(SimulateScansInMap(Room(), At(2.25, 3.0, M_PI / 2), o)[0].ranges[180], 3.0, 1e-5);
}

TEST(MapLaser, NothingWithinRangeIsNoReturn) {
  MapLaserOptions o;
  o.noise = 0.0;
  o.max_range = 2.0;
  const auto s = SimulateScansInMap(Room(), At(3.0, 4.0, 0.0), o)[0];
  for (std::size_t i = 0; i < s.ranges.size(); ++i) EXPECT_FALSE(s.IsReturn(i)) << i;
  // A laser outside the map looking away from it sees nothing; looking at it, the wall.
  o.max_range = 50.0;
  const auto out = SimulateScansInMap(Room(), At(-3.0, 4.0, 0.0), o)[0];
  EXPECT_NEAR(out.ranges[90], 3.0, 1e-5);  // straight ahead: the outer face at x = 0
  EXPECT_FALSE(SimulateScansInMap(Room(), At(-3.0, 4.0, M_PI), o)[0].IsReturn(90));
}

TEST(MapLaser, NoiseAndDropoutFollowTheSeed) {
  MapLaserOptions o;
  o.noise = 0.02;
  o.dropout = 0.1;
  core::Trajectory path;
  for (int k = 0; k < 20; ++k) path.Add(k * 0.1, At(2.0 + 0.2 * k, 3.0, 0.05 * k)[0].pose);
  const auto a = SimulateScansInMap(Room(), path, o);
  const auto b = SimulateScansInMap(Room(), path, o);
  o.seed = 2;
  const auto c = SimulateScansInMap(Room(), path, o);
  o.noise = 0.0;
  o.dropout = 0.0;
  const auto exact = SimulateScansInMap(Room(), path, o);
  double sum = 0.0, sum2 = 0.0;
  int n = 0, lost = 0, total = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].ranges, b[k].ranges);
    EXPECT_NE(a[k].ranges, c[k].ranges);
    for (std::size_t i = 0; i < a[k].ranges.size(); ++i) {
      if (!exact[k].IsReturn(i)) continue;
      ++total;
      if (!a[k].IsReturn(i)) {
        ++lost;
        continue;
      }
      const double e = a[k].ranges[i] - exact[k].ranges[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  ASSERT_GT(n, 3000);
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.002);
  EXPECT_NEAR(static_cast<double>(lost) / total, 0.1, 0.02);
}

TEST(MapLaser, InvalidOptionsAreRejected) {
  MapLaserOptions o;
  o.beams = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("beams"), std::string::npos);
  EXPECT_THROW(SimulateScansInMap(Room(), At(1, 1, 0), o), std::invalid_argument);
  o = MapLaserOptions();
  o.max_range = 0.01;
  EXPECT_FALSE(o.IsValid(nullptr));
  o = MapLaserOptions();
  EXPECT_THROW(SimulateScansInMap(core::OccupancyGrid(), At(1, 1, 0), o), std::invalid_argument);
}

}  // namespace
}  // namespace headway::sim
