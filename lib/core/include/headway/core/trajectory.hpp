#pragma once
// A timestamped trajectory: poses T_frame_sensor at increasing timestamps (seconds).

#include <cstddef>
#include <optional>
#include <vector>

#include "headway/core/pose.hpp"

namespace headway::core {

struct StampedPose {
  double stamp = 0.0;  // seconds
  Pose3 pose;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<StampedPose> poses);

  // Appends a pose; stamps must not decrease (checked by IsSorted, not here).
  void Add(double stamp, const Pose3& pose) { poses_.push_back({stamp, pose}); }
  void SortByStamp();
  bool IsSorted() const;

  std::size_t size() const { return poses_.size(); }
  bool empty() const { return poses_.empty(); }
  const StampedPose& operator[](std::size_t i) const { return poses_[i]; }
  const std::vector<StampedPose>& poses() const { return poses_; }
  auto begin() const { return poses_.begin(); }
  auto end() const { return poses_.end(); }

  // Pose at `stamp` by linear/slerp interpolation between the neighbouring poses; nullopt outside
  // [front, back] or when the neighbours are more than `max_gap` seconds apart. Requires sorted.
  std::optional<Pose3> At(double stamp, double max_gap = 1e9) const;

  // Index of the pose whose stamp is nearest to `stamp`; nullopt when empty. Requires sorted.
  std::optional<std::size_t> Nearest(double stamp) const;

  // Every pose left-multiplied by T (re-expresses the trajectory in another frame).
  Trajectory Transformed(const Pose3& T_new_old) const;
  // Every pose right-multiplied by T (changes which sensor the poses describe).
  Trajectory RightMultiplied(const Pose3& T_old_new) const;

  // Path length in metres (sum of consecutive translation distances).
  double Length() const;

 private:
  std::vector<StampedPose> poses_;
};

// A keyframe of a run: its index in the sequence's associated frame list and its stamp.
struct KeyframeEntry {
  std::size_t frame = 0;
  double stamp = 0.0;  // seconds
};

}  // namespace headway::core
