#pragma once
// Absolute trajectory error as TUM's evaluate_ate.py computes it: stamps associated as
// associate.py does, the estimate aligned to the ground truth by Horn's method (Umeyama with
// --sim3), error = distance between aligned positions.

#include <string>
#include <utility>
#include <vector>

#include "headway/core/trajectory.hpp"
#include "headway/eval/stats.hpp"

namespace headway::eval {

struct AteOptions {
  double max_difference = 0.02;  // seconds; pairs must be strictly closer
  double offset = 0.0;           // seconds added to the estimate's stamps
  double scale = 1.0;            // fixed factor applied to the estimate's positions
  bool sim3 = false;             // also estimate a scale in the alignment

  bool IsValid(std::string* why) const;
};

// Maps estimate positions onto the ground truth: p_gt = scale * rotation * p_est + translation.
struct Alignment {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
};

struct AteResult {
  ErrorStats error;  // metres
  Alignment alignment;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (ground-truth index, estimate index)
  std::vector<double> errors;                              // per pair, metres
};

// Throws std::invalid_argument when fewer than 2 (3 for a well-defined rotation) pairs associate.
AteResult ComputeAte(const core::Trajectory& groundtruth, const core::Trajectory& estimate,
                     const AteOptions& options = {});

}  // namespace headway::eval
