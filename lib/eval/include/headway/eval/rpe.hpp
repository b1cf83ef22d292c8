#pragma once
// Relative pose error as TUM's evaluate_rpe.py computes it with --fixed_delta: for every estimate
// pose i, the pose j whose index (frames), stamp (seconds) or path length (metres) is closest to
// i's plus delta; pairs whose j is the last pose are skipped, as the script does; ground-truth
// poses are the nearest in time, within twice the median ground-truth interval.
// Error of a pair, as the script writes it: E = (P_j^-1 P_i)^-1 (Q_j^-1 Q_i), Q ground truth,
// P estimate (its relative translation scaled).

#include <string>

#include "headway/core/trajectory.hpp"
#include "headway/eval/stats.hpp"

namespace headway::eval {

enum class DeltaUnit { kFrames, kSeconds, kMetres };

// "frames"/"f", "seconds"/"s", "metres"/"meters"/"m"; false when unknown.
bool ParseDeltaUnit(const std::string& text, DeltaUnit* unit);
std::string DeltaUnitName(DeltaUnit unit);

struct RpeOptions {
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::kFrames;
  double offset = 0.0;  // seconds added to the estimate's stamps
  double scale = 1.0;   // factor applied to the estimate's relative translations

  bool IsValid(std::string* why) const;
};

struct RpeResult {
  ErrorStats translation;     // metres
  ErrorStats rotation_deg;    // degrees
  ErrorStats gt_translation;  // length of the ground-truth relative motions, metres
};

// Throws std::invalid_argument when fewer than 2 pairs remain.
RpeResult ComputeRpe(const core::Trajectory& groundtruth, const core::Trajectory& estimate,
                     const RpeOptions& options = {});

}  // namespace headway::eval
