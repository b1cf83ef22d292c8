#pragma once
// A regular 2D grid in the map XY plane. Cell (ix, iy) covers
// [origin.x + ix * resolution, +resolution) x [origin.y + iy * resolution, +resolution);
// iy = 0 is the bottom row (smallest y). The grid is axis-aligned in the map frame.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace headway::core {

template <typename T>
class Grid2D {
 public:
  Grid2D() = default;
  Grid2D(int width, int height, double resolution, const Eigen::Vector2d& origin, T fill)
      : width_(width),
        height_(height),
        resolution_(resolution),
        origin_(origin),
        data_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill) {}

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }          // metres per cell
  const Eigen::Vector2d& origin() const { return origin_; }  // lower-left corner of cell (0, 0)

  bool Contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  T& at(int ix, int iy) { return data_[Index(ix, iy)]; }
  const T& at(int ix, int iy) const { return data_[Index(ix, iy)]; }
  const std::vector<T>& data() const { return data_; }
  std::vector<T>& data() { return data_; }

  // Cell holding map point (x, y), or nullopt when outside.
  std::optional<Eigen::Vector2i> CellOf(const Eigen::Vector2d& p) const {
    const int ix = static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_));
    const int iy = static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_));
    if (!Contains(ix, iy)) return std::nullopt;
    return Eigen::Vector2i(ix, iy);
  }
  // Centre of a cell in map coordinates.
  Eigen::Vector2d CenterOf(int ix, int iy) const {
    return origin_ + resolution_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }

 private:
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(ix);
  }

  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  Eigen::Vector2d origin_{0.0, 0.0};
  std::vector<T> data_;
};

// Occupancy as ROS nav_msgs/OccupancyGrid: 0..100 = probability of occupancy in percent,
// -1 = unknown.
constexpr std::int8_t kUnknownOccupancy = -1;
using OccupancyGrid = Grid2D<std::int8_t>;
// Cost values as costmap_2d: 0 free .. 252 inflated, 253 inscribed, 254 lethal, 255 unknown.
using CostGrid = Grid2D<std::uint8_t>;

}  // namespace headway::core
