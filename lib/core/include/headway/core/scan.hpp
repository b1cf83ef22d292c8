#pragma once
// A planar laser scan in the laser frame (x forward, y left, z up).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "headway/core/pose.hpp"

namespace headway::core {

struct LaserScan {
  double stamp = 0.0;            // seconds
  double angle_min = 0.0;        // radians, angle of the first beam (counter-clockwise positive)
  double angle_increment = 0.0;  // radians between beams
  double range_min = 0.0;        // metres; shorter readings are invalid
  double range_max = 0.0;        // metres; readings >= range_max are no return
  std::vector<float> ranges;     // metres

  // Pose of the laser in the log's world frame, where the log has one (CARMEN's corrected pose).
  std::optional<Pose2> pose;
  // Odometry pose of the laser, where the log has one.
  std::optional<Pose2> odometry;

  double Angle(std::size_t i) const { return angle_min + static_cast<double>(i) * angle_increment; }
  bool IsReturn(std::size_t i) const {
    const double r = ranges[i];
    return r >= range_min && r < range_max && r > 0.0;
  }
  // End points of all returns in the laser frame, metres.
  std::vector<Eigen::Vector2d> Points() const;
};

}  // namespace headway::core
