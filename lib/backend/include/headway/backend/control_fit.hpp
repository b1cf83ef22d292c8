#pragma once
// Least-squares rigid fit of surveyed control points: the transform from the run's map frame to
// the mine's survey frame (the paper's earth/roadway frames), with its residuals.

#include <Eigen/Core>
#include <vector>

#include "headway/core/pose.hpp"

namespace headway::backend {

struct ControlFit {
  core::Pose3 T_mine_map;
  double rms = 0.0;  // metres, of |T_mine_map * map - mine| over the points
  double max = 0.0;  // metres
};

// Needs at least three points not on one line; throws std::invalid_argument otherwise.
ControlFit FitControlPoints(const std::vector<Eigen::Vector3d>& map,
                            const std::vector<Eigen::Vector3d>& mine);

}  // namespace headway::backend
