#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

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
  if (threads < 0) return fail("loopclose.threads >= 0");
  return true;
}

namespace {

// The L1 scores of one keyframe's words against every earlier keyframe at once, through an
// inverted file (word -> the keyframes holding it, with their weights): the same terms as
// core::BowScore, added in the same order (increasing word), so the same doubles; the work is
// the postings of the query's words rather than every pair of word lists (quadratic in the
// keyframes, most of loopclose's time on a hand-held sweep where nearly every frame is one).
class InvertedFile {
 public:
  explicit InvertedFile(std::size_t keyframes) : sums_(keyframes, 0.0) {}
  void Add(std::size_t keyframe, const core::BowVector& bow) {
    for (const auto& [w, x] : bow) {
      if (static_cast<std::size_t>(w) >= postings_.size()) {
        postings_.resize(static_cast<std::size_t>(w) + 1);
      }
      postings_[static_cast<std::size_t>(w)].emplace_back(static_cast<std::uint32_t>(keyframe), x);
    }
  }
  // shared[j], for every keyframe j added (0 for the rest), such that 0.5 * shared[j] is
  // core::BowScore(query, bow of j).
  const std::vector<double>& Shared(const core::BowVector& query) {
    for (std::size_t j : touched_) sums_[j] = 0.0;
    touched_.clear();
    for (const auto& [w, x] : query) {
      if (static_cast<std::size_t>(w) >= postings_.size()) continue;
      for (const auto& [j, y] : postings_[static_cast<std::size_t>(w)]) {
        if (sums_[j] == 0.0) touched_.push_back(j);
        sums_[j] += core::BowSharedTerm(x, y);
      }
    }
    return sums_;
  }

 private:
  // 8 bytes a posting, as much again as the keyframes' word vectors.
  std::vector<std::vector<std::pair<std::uint32_t, float>>> postings_;
  std::vector<double> sums_;
  std::vector<std::size_t> touched_;
};

}  // namespace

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
  // 1. Candidates, keyframe after keyframe (the temporal check reads the earlier keyframes'
  // best candidates): scored by words, then checked in time and space.
  std::vector<long> previous_best(n, -1);  // best earlier keyframe found for each keyframe
  std::vector<std::vector<std::pair<double, std::size_t>>> to_verify(n);
  InvertedFile inverted(n);
  for (std::size_t i = 1; i < n; ++i) {
    if (i >= 2) inverted.Add(i - 2, bow[i - 2]);  // the keyframes before the previous one
    const std::vector<double>& shared = inverted.Shared(bow[i]);
    const double reference = core::BowScore(bow[i], bow[i - 1]);
    std::vector<std::pair<double, std::size_t>> scored;
    for (std::size_t j = 0; j + 1 < i; ++j) {
      if (keyframes[i].stamp - keyframes[j].stamp < o.min_gap) continue;
      const double s = 0.5 * shared[j];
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
    for (const auto& c : scored) {
      if (to_verify[i].size() >= static_cast<std::size_t>(o.candidates)) break;
      if (consistent(c.second)) to_verify[i].push_back(c);
    }
  }

  // 2. Geometric verification, each keyframe's candidates in order until one holds: keyframes
  // are independent of each other here, so they are spread over threads and gathered in order
  // (the result does not depend on the thread count).
  struct Verdict {
    std::size_t tried = 0;
    std::optional<Loop> loop;
  };
  std::vector<Verdict> verdicts(n);
  auto verify = [&](std::size_t i) {
    Verdict& v = verdicts[i];
    for (const auto& [s, j] : to_verify[i]) {
      ++v.tried;
      const auto& fa = frames[keyframes[j].frame];
      const auto& fb = frames[keyframes[i].frame];
      const core::FrameMatches m = features::MatchPair(fa, fb, features::MatchOptions{});
      odometry::RegistrationOptions reg = registration;
      reg.ransac.min_inliers = std::max(reg.ransac.min_inliers, o.min_inliers);
      const auto r = odometry::RegisterFramePair(source, camera, fa, fb, m, reg);
      if (!r.ok) continue;
      // The loop may correct the odometry only by a plausible amount.
      const core::Pose3 odo = pose(j).Inverse() * pose(i);
      const double correction = (odo.translation() - r.T_a_b.translation()).norm();
      if (correction > o.max_correction + 0.05 * (travelled[i] - travelled[j])) continue;
      Loop loop;
      loop.from = static_cast<int>(keyframes[j].frame);
      loop.to = static_cast<int>(keyframes[i].frame);
      loop.score = s;
      loop.inliers = r.inliers;
      loop.T_from_to = r.T_a_b;
      loop.information = r.information;
      v.loop = loop;
      return;  // one loop per keyframe
    }
  };
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{1}, done{1};
  std::mutex progress_mutex;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  auto work = [&](std::size_t w) {
    try {
      for (std::size_t i = next++; i < n; i = next++) {
        verify(i);
        const std::size_t k = ++done;
        if (progress) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          progress(k, n);
        }
      }
    } catch (...) {
      errors[w] = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, static_cast<std::size_t>(w));
  work(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  for (const Verdict& v : verdicts) {
    result.candidates += v.tried;
    if (v.loop) {
      ++result.verified;
      result.loops.push_back(*v.loop);
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace headway::loopclose
