#include "headway/eval/drift.hpp"

#include <algorithm>
#include <cmath>

namespace headway::eval {

std::vector<DriftEntry> ComputeDrift(const core::Trajectory& gt, const core::Trajectory& est,
                                     const std::vector<std::pair<std::size_t, std::size_t>>& pairs,
                                     const DriftOptions& options) {
  std::vector<double> distance(pairs.size(), 0.0);
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    distance[k] =
        distance[k - 1] +
        (gt[pairs[k].first].pose.translation() - gt[pairs[k - 1].first].pose.translation()).norm();
  }
  std::vector<DriftEntry> entries;
  for (double length : options.lengths) {
    DriftEntry entry;
    entry.length_m = length;
    double sum_t = 0.0, sum_r = 0.0;
    for (std::size_t s = 0; s < pairs.size(); ++s) {
      const auto it = std::lower_bound(distance.begin() + static_cast<std::ptrdiff_t>(s),
                                       distance.end(), distance[s] + length);
      if (it == distance.end()) break;
      const std::size_t e = static_cast<std::size_t>(it - distance.begin());
      const core::Pose3 gt_rel = gt[pairs[s].first].pose.Inverse() * gt[pairs[e].first].pose;
      const core::Pose3 est_raw = est[pairs[s].second].pose.Inverse() * est[pairs[e].second].pose;
      const core::Pose3 est_rel(est_raw.rotation(), options.scale * est_raw.translation());
      const core::Pose3 error = est_rel.Inverse() * gt_rel;
      sum_t += error.translation().norm() / length;
      sum_r += error.Angle() / length;
      ++entry.segments;
    }
    if (entry.segments == 0) continue;
    entry.trans_pct = 100.0 * sum_t / static_cast<double>(entry.segments);
    entry.rot_deg_per_m = sum_r / static_cast<double>(entry.segments) * 180.0 / M_PI;
    entries.push_back(entry);
  }
  return entries;
}

}  // namespace headway::eval
