#include "headway/eval/loops.hpp"

#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

namespace headway::eval {
namespace {

// The ground-truth pose nearest in time, when within max_difference (TUM's association).
std::optional<core::Pose3> Nearest(const core::Trajectory& gt, double stamp,
                                   double max_difference) {
  const auto i = gt.Nearest(stamp);
  if (!i || std::abs(gt[*i].stamp - stamp) > max_difference) return std::nullopt;
  return gt[*i].pose;
}

}  // namespace

LoopEvaluation EvaluateLoops(const core::Trajectory& gt, const std::vector<double>& stamps,
                             const std::vector<LoopClaim>& loops, const LoopEvalOptions& o) {
  constexpr double kDeg = M_PI / 180.0;
  LoopEvaluation r;
  std::vector<double> t_err, r_err;
  std::set<double> recalled_stamps;
  for (const auto& l : loops) {
    ++r.loops;
    const auto a = Nearest(gt, l.from_stamp, o.max_difference);
    const auto b = Nearest(gt, l.to_stamp, o.max_difference);
    if (!a || !b) {
      ++r.unmatched;
      continue;
    }
    const core::Pose3 error = (a->Inverse() * *b).Inverse() * l.T_from_to;
    if (error.translation().norm() <= o.max_translation &&
        error.Angle() <= o.max_angle_deg * kDeg) {
      ++r.true_loops;
      t_err.push_back(error.translation().norm());
      r_err.push_back(error.Angle() / kDeg);
      recalled_stamps.insert(l.to_stamp);
    } else {
      ++r.false_loops;
    }
  }
  std::vector<std::pair<double, core::Pose3>> kf;
  for (double s : stamps) {
    if (const auto p = Nearest(gt, s, o.max_difference)) kf.emplace_back(s, *p);
  }
  if (kf.empty() && !stamps.empty()) {
    throw std::invalid_argument("no keyframe has a ground-truth pose within " +
                                std::to_string(o.max_difference) + " s");
  }
  for (std::size_t j = 0; j < kf.size(); ++j) {
    bool revisit = false;
    for (std::size_t i = 0; i < j && !revisit; ++i) {
      if (kf[j].first - kf[i].first < o.min_gap) break;  // stamps increase: the rest are closer
      const core::Pose3 d = kf[i].second.Inverse() * kf[j].second;
      revisit =
          d.translation().norm() <= o.revisit_distance && d.Angle() <= o.revisit_angle_deg * kDeg;
    }
    if (!revisit) continue;
    ++r.revisits;
    if (recalled_stamps.count(kf[j].first)) ++r.recalled;
  }
  const std::size_t judged = r.true_loops + r.false_loops;
  r.precision = judged ? static_cast<double>(r.true_loops) / judged : 0.0;
  r.recall = r.revisits ? static_cast<double>(r.recalled) / r.revisits : 0.0;
  r.translation_error = ComputeStats(t_err);
  r.rotation_error_deg = ComputeStats(r_err);
  return r;
}

}  // namespace headway::eval
