#pragma once
// Loop-closure precision and recall against ground truth: which accepted loops join the places
// they claim to (their relative pose within a tolerance of the truth's), and how many of the
// keyframes that revisit a place got a loop.

#include <cstddef>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/trajectory.hpp"
#include "headway/eval/stats.hpp"

namespace headway::eval {

struct LoopClaim {
  double from_stamp = 0.0, to_stamp = 0.0;  // the two keyframes, seconds (from earlier)
  core::Pose3 T_from_to;                    // the loop's measurement, camera `to` in camera `from`
};

struct LoopEvalOptions {
  double max_translation = 0.20;  // metres: a loop within this (and the angle) of the truth is true
  double max_angle_deg = 3.0;
  double revisit_distance = 1.0;    // metres between the cameras of a revisit ...
  double revisit_angle_deg = 30.0;  // ... and degrees between their orientations ...
  double min_gap = 10.0;            // ... seen at least this many seconds apart (loopclose's gap)
  double max_difference = 0.02;     // seconds between a keyframe stamp and its ground-truth pose
};

struct LoopEvaluation {
  std::size_t loops = 0, true_loops = 0, false_loops = 0, unmatched = 0;  // unmatched: no gt pose
  double precision = 0.0;                                                 // true / (true + false)
  std::size_t revisits = 0;      // keyframes that revisit a place seen >= min_gap earlier
  std::size_t recalled = 0;      // of those, the later end of a true loop
  double recall = 0.0;           // recalled / revisits
  ErrorStats translation_error;  // of the true loops, metres
  ErrorStats rotation_error_deg;
};

// `keyframe_stamps`: every keyframe's stamp (revisits are counted among them); `groundtruth`:
// T_world_camera. Throws std::invalid_argument when no keyframe has a ground-truth pose.
LoopEvaluation EvaluateLoops(const core::Trajectory& groundtruth,
                             const std::vector<double>& keyframe_stamps,
                             const std::vector<LoopClaim>& loops,
                             const LoopEvalOptions& options = {});

}  // namespace headway::eval
