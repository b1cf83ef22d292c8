#pragma once
// Grid cells of a beam: Bresenham's line from the origin's cell up to, not including, the end's.

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>

namespace headway::laser::internal {

inline Eigen::Vector2i CellIndex(const Eigen::Vector2d& p, const Eigen::Vector2d& origin,
                                 double resolution) {
  return {static_cast<int>(std::floor((p.x() - origin.x()) / resolution)),
          static_cast<int>(std::floor((p.y() - origin.y()) / resolution))};
}

// The beam's end moved one cell towards the origin: free space is cleared only up to a cell
// short of a return, so returns just beyond a cell boundary do not erode the wall's near cells
// (which would shift walls half a cell away from the sensor).
inline Eigen::Vector2d ClearEnd(const Eigen::Vector2d& origin, const Eigen::Vector2d& end,
                                double resolution) {
  const Eigen::Vector2d d = end - origin;
  const double n = d.norm();
  return n <= resolution ? origin : Eigen::Vector2d(origin + d * ((n - resolution) / n));
}

template <typename Visit>
void TraceCells(const Eigen::Vector2i& from, const Eigen::Vector2i& to, Visit&& visit) {
  int x = from.x(), y = from.y();
  const int dx = std::abs(to.x() - x), dy = -std::abs(to.y() - y);
  const int sx = x < to.x() ? 1 : -1, sy = y < to.y() ? 1 : -1;
  int err = dx + dy;
  while (x != to.x() || y != to.y()) {
    visit(x, y);
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x += sx;
    if (e2 <= dx) err += dx, y += sy;
  }
}

}  // namespace headway::laser::internal
