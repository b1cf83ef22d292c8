#include <algorithm>
#include <chrono>
#include <cmath>

#include "headway/core/options.hpp"
#include "headway/features/match.hpp"
#include "headway/loopclose/loopclose.hpp"

namespace headway::loopclose {

bool LoopOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(alpha > 0 && alpha <= 1.5)) return fail("loopclose.alpha in (0, 1.5]");
  if (!(min_score >= 0 && min_score < 1)) return fail("loopclose.min_score in [0, 1)");
  if (!(min_gap >= 0)) return fail("loopclose.min_gap >= 0");
  if (consistency < 1 || candidates < 1 || min_inliers < 3) {
    return fail("loopclose: consistency >= 1, candidates >= 1, min_inliers >= 3");
  }
  if (!(max_distance > 0 && max_correction > 0))
    return fail("loopclose distances must be positive");
  return true;
}

LoopResult DetectLoops(const core::RgbdFrames& source, const core::CameraIntrinsics& camera,
                       const std::vector<core::FrameFeatures>& frames,
                       const std::vector<core::KeyframeEntry>& keyframes,
                       const core::PoseGraph3& graph, const core::Vocabulary& vocabulary,
                       const LoopOptions& o, const odometry::RegistrationOptions& registration,
                       const core::ProgressFn& progress) {
  core::RequireValid(o);
  if (vocabulary.empty()) throw std::invalid_argument("the vocabulary is empty");
  const auto start = std::chrono::steady_clock::now();
  LoopResult result;
  const std::size_t n = keyframes.size();
  std::vector<core::BowVector> bow(n);
  std::vector<double> travelled(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = keyframes[i].frame;
    if (f >= frames.size() || !graph.vertices.count(static_cast<int>(f))) {
      throw std::invalid_argument("keyframe " + std::to_string(f) + " has no features or vertex");
    }
    bow[i] = vocabulary.Transform(frames[f].keypoints);
    if (i > 0) {
      travelled[i] = travelled[i - 1] +
                     (graph.vertices.at(static_cast<int>(f)).translation() -
                      graph.vertices.at(static_cast<int>(keyframes[i - 1].frame)).translation())
                         .norm();
    }
  }
  auto pose = [&](std::size_t i) {
    return graph.vertices.at(static_cast<int>(keyframes[i].frame));
  };
  // Candidate (best earlier keyframe) found for the previous keyframes, for temporal consistency.
  std::vector<long> previous_best(n, -1);
  features::MatchOptions match;
  for (std::size_t i = 1; i < n; ++i) {
    if (progress) progress(i + 1, n);
    const double reference = core::BowScore(bow[i], bow[i - 1]);
    std::vector<std::pair<double, std::size_t>> scored;
    for (std::size_t j = 0; j + 1 < i; ++j) {
      if (keyframes[i].stamp - keyframes[j].stamp < o.min_gap) continue;
      const double s = core::BowScore(bow[i], bow[j]);
      if (s < o.min_score || s < o.alpha * reference) continue;
      // Spatial consistency with the odometry, allowing for its drift.
      const double gap = travelled[i] - travelled[j];
      if ((pose(i).translation() - pose(j).translation()).norm() > o.max_distance + 0.05 * gap) {
        continue;
      }
      scored.emplace_back(s, j);
    }
    std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    if (!scored.empty()) previous_best[i] = static_cast<long>(scored.front().second);
    // Temporal consistency: the previous keyframes' best candidates lie near this one's.
    auto consistent = [&](std::size_t j) {
      for (int c = 1; c < o.consistency; ++c) {
        if (static_cast<long>(i) - c < 0) return false;
        const long pb = previous_best[i - static_cast<std::size_t>(c)];
        if (pb < 0 || std::abs(pb - static_cast<long>(j)) > 3) return false;
      }
      return true;
    };
    int tried = 0;
    for (const auto& [s, j] : scored) {
      if (tried >= o.candidates) break;
      if (!consistent(j)) continue;
      ++tried;
      ++result.candidates;
      const auto& fa = frames[keyframes[j].frame];
      const auto& fb = frames[keyframes[i].frame];
      const core::FrameMatches m = features::MatchPair(fa, fb, match);
      odometry::RegistrationOptions reg = registration;
      reg.ransac.min_inliers = std::max(reg.ransac.min_inliers, o.min_inliers);
      const auto r = odometry::RegisterFramePair(source, camera, fa, fb, m, reg);
      if (!r.ok) continue;
      // The loop may correct the odometry only by a plausible amount.
      const core::Pose3 odo = pose(j).Inverse() * pose(i);
      const double correction = (odo.translation() - r.T_a_b.translation()).norm();
      if (correction > o.max_correction + 0.05 * (travelled[i] - travelled[j])) continue;
      ++result.verified;
      Loop loop;
      loop.from = static_cast<int>(keyframes[j].frame);
      loop.to = static_cast<int>(keyframes[i].frame);
      loop.score = s;
      loop.inliers = r.inliers;
      loop.T_from_to = r.T_a_b;
      loop.information = r.information;
      result.loops.push_back(loop);
      break;  // one loop per keyframe
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace headway::loopclose
