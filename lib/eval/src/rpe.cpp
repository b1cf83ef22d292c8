#include "headway/eval/rpe.hpp"

#include <cmath>
#include <stdexcept>

#include "headway/core/options.hpp"

namespace headway::eval {
namespace {

// evaluate_rpe.py's find_closest_index, reproduced exactly (it is a bisection that keeps the best
// element it visits; ties go to the first one visited).
std::size_t FindClosestIndex(const std::vector<double>& list, double t) {
  std::size_t beginning = 0, end = list.size(), best = 0;
  double difference = std::abs(list[0] - t);
  while (beginning < end) {
    const std::size_t middle = (end + beginning) / 2;
    if (std::abs(list[middle] - t) < difference) {
      difference = std::abs(list[middle] - t);
      best = middle;
    }
    if (t == list[middle]) return middle;
    if (list[middle] > t) {
      end = middle;
    } else {
      beginning = middle + 1;
    }
  }
  return best;
}

core::Pose3 Scaled(const core::Pose3& p, double s) {
  return core::Pose3(p.rotation(), s * p.translation());
}

}  // namespace

bool ParseDeltaUnit(const std::string& text, DeltaUnit* unit) {
  if (text == "frames" || text == "f") {
    *unit = DeltaUnit::kFrames;
  } else if (text == "seconds" || text == "s") {
    *unit = DeltaUnit::kSeconds;
  } else if (text == "metres" || text == "meters" || text == "m") {
    *unit = DeltaUnit::kMetres;
  } else {
    return false;
  }
  return true;
}

std::string DeltaUnitName(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames:
      return "frames";
    case DeltaUnit::kSeconds:
      return "seconds";
    case DeltaUnit::kMetres:
      return "metres";
  }
  return "frames";
}

bool RpeOptions::IsValid(std::string* why) const {
  if (!(delta > 0)) {
    if (why) *why = "delta must be positive";
    return false;
  }
  if (!(scale > 0)) {
    if (why) *why = "scale must be positive";
    return false;
  }
  return true;
}

RpeResult ComputeRpe(const core::Trajectory& gt, const core::Trajectory& est,
                     const RpeOptions& options) {
  core::RequireValid(options);
  if (gt.size() < 2 || est.size() < 2) {
    throw std::invalid_argument("both trajectories need at least 2 poses");
  }
  std::vector<double> gt_stamps, est_stamps;
  for (const auto& p : gt) gt_stamps.push_back(p.stamp);
  for (const auto& p : est) est_stamps.push_back(p.stamp);

  std::vector<double> index(est.size());
  double length = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    switch (options.unit) {
      case DeltaUnit::kFrames:
        index[i] = static_cast<double>(i);
        break;
      case DeltaUnit::kSeconds:
        index[i] = est_stamps[i];
        break;
      case DeltaUnit::kMetres:
        if (i > 0) length += (est[i].pose.translation() - est[i - 1].pose.translation()).norm();
        index[i] = length;
        break;
    }
  }

  std::vector<double> intervals;
  for (std::size_t i = 1; i < gt_stamps.size(); ++i) {
    intervals.push_back(gt_stamps[i] - gt_stamps[i - 1]);
  }
  const double max_time_difference = 2.0 * ComputeStats(intervals).median;

  std::vector<double> trans, rot, gt_trans;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const std::size_t j = FindClosestIndex(index, index[i] + options.delta);
    if (j == est.size() - 1) continue;
    const double t0 = est_stamps[i] + options.offset;
    const double t1 = est_stamps[j] + options.offset;
    const std::size_t g0 = FindClosestIndex(gt_stamps, t0);
    const std::size_t g1 = FindClosestIndex(gt_stamps, t1);
    if (std::abs(gt_stamps[g0] - t0) > max_time_difference ||
        std::abs(gt_stamps[g1] - t1) > max_time_difference) {
      continue;
    }
    // As the script: ominus(a, b) = a^-1 b, error = ominus(ominus(P_j, P_i), ominus(Q_j, Q_i)).
    const core::Pose3 est_rel = Scaled(est[j].pose.Inverse() * est[i].pose, options.scale);
    const core::Pose3 gt_rel = gt[g1].pose.Inverse() * gt[g0].pose;
    const core::Pose3 error = est_rel.Inverse() * gt_rel;
    trans.push_back(error.translation().norm());
    rot.push_back(error.Angle() * 180.0 / M_PI);
    gt_trans.push_back(gt_rel.translation().norm());
  }
  if (trans.size() < 2) {
    throw std::invalid_argument("fewer than 2 pose pairs match the ground truth in time");
  }
  return {ComputeStats(trans), ComputeStats(rot), ComputeStats(gt_trans)};
}

}  // namespace headway::eval
