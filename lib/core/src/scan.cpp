#include "headway/core/scan.hpp"

#include <cmath>

namespace headway::core {

std::vector<Eigen::Vector2d> LaserScan::Points() const {
  std::vector<Eigen::Vector2d> points;
  points.reserve(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (!IsReturn(i)) continue;
    const double a = Angle(i);
    points.emplace_back(ranges[i] * std::cos(a), ranges[i] * std::sin(a));
  }
  return points;
}

}  // namespace headway::core
