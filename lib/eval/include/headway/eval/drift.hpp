#pragma once
// Drift over segment lengths, KITTI style: for every associated pose as a start, the first pose
// at least L metres further along the ground-truth path ends the segment; the error of the
// segment is E = (P_s^-1 P_e)^-1 (Q_s^-1 Q_e); translation drift |t(E)| / L, rotation angle(E) / L.

#include <utility>
#include <vector>

#include "headway/core/trajectory.hpp"

namespace headway::eval {

struct DriftOptions {
  std::vector<double> lengths{1.0, 2.0, 5.0, 10.0, 20.0};  // metres
  double scale = 1.0;  // factor applied to the estimate's relative translations
};

struct DriftEntry {
  double length_m = 0.0;
  double trans_pct = 0.0;      // mean of 100 |t(E)| / L
  double rot_deg_per_m = 0.0;  // mean of angle(E) / L in degrees per metre
  std::size_t segments = 0;
};

// `pairs` are (ground-truth index, estimate index) associations in time order, as ComputeAte
// returns. Lengths longer than the path get no entry.
std::vector<DriftEntry> ComputeDrift(const core::Trajectory& groundtruth,
                                     const core::Trajectory& estimate,
                                     const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                                     const DriftOptions& options = {});

}  // namespace headway::eval
