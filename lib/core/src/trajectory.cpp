#include "headway/core/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace headway::core {

Trajectory::Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {}

void Trajectory::SortByStamp() {
  std::stable_sort(poses_.begin(), poses_.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; });
}

bool Trajectory::IsSorted() const {
  return std::is_sorted(
      poses_.begin(), poses_.end(),
      [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; });
}

std::optional<Pose3> Trajectory::At(double stamp, double max_gap) const {
  if (poses_.empty() || stamp < poses_.front().stamp || stamp > poses_.back().stamp) {
    return std::nullopt;
  }
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), stamp,
                             [](const StampedPose& p, double t) { return p.stamp < t; });
  if (hi->stamp == stamp) return hi->pose;
  auto lo = hi - 1;
  const double gap = hi->stamp - lo->stamp;
  if (gap > max_gap) return std::nullopt;
  return Interpolate(lo->pose, hi->pose, (stamp - lo->stamp) / gap);
}

std::optional<std::size_t> Trajectory::Nearest(double stamp) const {
  if (poses_.empty()) return std::nullopt;
  auto hi = std::lower_bound(poses_.begin(), poses_.end(), stamp,
                             [](const StampedPose& p, double t) { return p.stamp < t; });
  if (hi == poses_.begin()) return 0;
  if (hi == poses_.end()) return poses_.size() - 1;
  auto lo = hi - 1;
  const auto i_hi = static_cast<std::size_t>(hi - poses_.begin());
  return (stamp - lo->stamp <= hi->stamp - stamp) ? i_hi - 1 : i_hi;
}

Trajectory Trajectory::Transformed(const Pose3& T_new_old) const {
  Trajectory out;
  out.poses_.reserve(poses_.size());
  for (const auto& p : poses_) out.Add(p.stamp, T_new_old * p.pose);
  return out;
}

Trajectory Trajectory::RightMultiplied(const Pose3& T_old_new) const {
  Trajectory out;
  out.poses_.reserve(poses_.size());
  for (const auto& p : poses_) out.Add(p.stamp, p.pose * T_old_new);
  return out;
}

double Trajectory::Length() const {
  double length = 0.0;
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    length += (poses_[i].pose.translation() - poses_[i - 1].pose.translation()).norm();
  }
  return length;
}

}  // namespace headway::core
