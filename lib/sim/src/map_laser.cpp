#include "headway/sim/map_laser.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "headway/core/options.hpp"
#include "seed.hpp"

namespace headway::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Distance (metres) from `origin` along the unit direction `dir` to the boundary of the first
// cell that stops a beam, at least `min_range` away; infinity when none within `max_range`.
// Amanatides & Woo's grid traversal, so a wall is met at its cell's face, not at a sample.
double CastRay(const core::OccupancyGrid& map, const Eigen::Vector2d& origin,
               const Eigen::Vector2d& dir, const MapLaserOptions& o) {
  const double res = map.resolution();
  const Eigen::Vector2d g = (origin - map.origin()) / res;  // cell units
  int ix = static_cast<int>(std::floor(g.x())), iy = static_cast<int>(std::floor(g.y()));
  const int step_x = dir.x() > 0 ? 1 : -1, step_y = dir.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // Beam length (cells) to the next vertical / horizontal cell boundary, and per cell crossed.
  const double delta_x = dir.x() != 0.0 ? 1.0 / std::abs(dir.x()) : inf;
  const double delta_y = dir.y() != 0.0 ? 1.0 / std::abs(dir.y()) : inf;
  double next_x = dir.x() != 0.0 ? (dir.x() > 0 ? ix + 1 - g.x() : g.x() - ix) * delta_x : inf;
  double next_y = dir.y() != 0.0 ? (dir.y() > 0 ? iy + 1 - g.y() : g.y() - iy) * delta_y : inf;
  const double max_cells = o.max_range / res, min_cells = o.min_range / res;
  double entered = 0.0;  // beam length at which the current cell was entered
  while (entered <= max_cells) {
    if (!map.Contains(ix, iy)) {
      // Outside the map nothing stops a beam; give up once it moves away for good.
      const bool leaving = (ix < 0 && step_x < 0) || (ix >= map.width() && step_x > 0) ||
                           (iy < 0 && step_y < 0) || (iy >= map.height() && step_y > 0);
      if (leaving) return inf;
    } else if (entered >= min_cells) {
      const int v = map.at(ix, iy);
      if (v >= o.occupied || (o.unknown_blocks && v == core::kUnknownOccupancy)) {
        return entered * res;
      }
    }
    if (next_x < next_y) {
      entered = next_x;
      next_x += delta_x;
      ix += step_x;
    } else {
      entered = next_y;
      next_y += delta_y;
      iy += step_y;
    }
  }
  return inf;
}

}  // namespace

bool MapLaserOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* what) {
    if (why) *why = what;
    return false;
  };
  if (beams < 1 || beams > 100000) return fail("map_laser.beams must be in [1, 100000]");
  if (!(fov > 0.0 && fov <= 360.0)) return fail("map_laser.fov must be in (0, 360] degrees");
  if (!(min_range >= 0.0 && max_range > min_range && max_range <= 1000.0))
    return fail("map_laser ranges need 0 <= min_range < max_range <= 1000 m");
  if (!(noise >= 0.0 && noise < 1.0)) return fail("map_laser.noise must be in [0, 1) m");
  if (!(dropout >= 0.0 && dropout < 1.0)) return fail("map_laser.dropout must be in [0, 1)");
  if (occupied < 1 || occupied > 100) return fail("map_laser.occupied must be in [1, 100]");
  return true;
}

std::vector<core::LaserScan> SimulateScansInMap(const core::OccupancyGrid& map,
                                                const core::Trajectory& laser_poses,
                                                const MapLaserOptions& o) {
  core::RequireValid(o);
  if (map.width() <= 0 || map.height() <= 0) throw std::invalid_argument("the map is empty");
  const double fov = o.fov * kDegToRad;
  // A full circle has no last beam on top of the first.
  const double increment = o.beams == 1 ? 0.0 : fov / (o.fov >= 360.0 ? o.beams : o.beams - 1);
  std::vector<core::LaserScan> scans;
  scans.reserve(laser_poses.size());
  for (std::size_t k = 0; k < laser_poses.size(); ++k) {
    const core::Pose2 pose = core::Pose2::FromPose3(laser_poses[k].pose);
    core::LaserScan scan;
    scan.stamp = laser_poses[k].stamp;
    scan.angle_min = -0.5 * fov;
    scan.angle_increment = increment;
    scan.range_min = o.min_range;
    scan.range_max = o.max_range;
    scan.pose = pose;
    scan.odometry = pose;
    scan.ranges.resize(static_cast<std::size_t>(o.beams));
    std::mt19937_64 rng(internal::StreamSeed(o.seed, k, 11));
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int i = 0; i < o.beams; ++i) {
      const double a = pose.theta() + scan.Angle(static_cast<std::size_t>(i));
      double r = CastRay(map, pose.translation(), Eigen::Vector2d(std::cos(a), std::sin(a)), o);
      // Draw both variates for every beam, so one beam's outcome does not shift the others'.
      const double n = gauss(rng), u = uniform(rng);
      if (std::isfinite(r)) {
        r += o.noise * n;
        if (u < o.dropout || r >= o.max_range) r = o.max_range;
        r = std::max(r, o.min_range);
      } else {
        r = o.max_range;
      }
      scan.ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
    }
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace headway::sim
