#include "headway/features/match.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "hamming.hpp"
#include "headway/core/options.hpp"

namespace headway::features {
namespace {

using internal::kWords;

std::vector<std::uint64_t> Words(const core::FrameFeatures& f) {
  std::vector<std::uint64_t> w(f.keypoints.size() * kWords);
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    std::memcpy(&w[i * kWords], f.keypoints[i].descriptor.data(), sizeof(core::Descriptor));
  }
  return w;
}

}  // namespace

bool MatchOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (window < 1 || window > 100) return fail("match.window in [1, 100]");
  if (!(min_factor >= 1.0)) return fail("match.min_factor >= 1");
  if (distance_floor < 0 || distance_floor > 256) return fail("match.distance_floor in [0, 256]");
  if (!(ratio >= 0.0 && ratio < 1.0)) return fail("match.ratio in [0, 1)");
  if (threads < 0) return fail("match.threads >= 0");
  return true;
}

core::FrameMatches MatchPair(const core::FrameFeatures& a, const core::FrameFeatures& b,
                             const MatchOptions& o) {
  core::FrameMatches out;
  out.frame_a = a.frame;
  out.frame_b = b.frame;
  if (a.keypoints.empty() || b.keypoints.empty()) return out;
  const std::vector<std::uint64_t> wa = Words(a), wb = Words(b);
  internal::Nearest n;
  internal::ScanDistances(wa.data(), a.keypoints.size(), wb.data(), b.keypoints.size(), n);
  struct Candidate {
    std::uint32_t query, train;
    int distance;
  };
  std::vector<Candidate> matches;
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    const int j = n.row_arg[i];
    if (o.ratio > 0.0 && b.keypoints.size() >= 2 && n.row_best[i] >= o.ratio * n.row_second[i]) {
      continue;
    }
    if (o.cross_check && n.col_arg[static_cast<std::size_t>(j)] != static_cast<int>(i)) continue;
    matches.push_back(
        {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), n.row_best[i]});
  }
  if (matches.empty()) return out;
  int min_distance = matches[0].distance;
  for (const auto& m : matches) min_distance = std::min(min_distance, m.distance);
  // The paper's filter: a match is kept when its distance is under twice the minimum distance,
  // with a floor so that a single near-perfect match does not reject everything.
  const double limit = std::max(o.min_factor * min_distance, static_cast<double>(o.distance_floor));
  for (const auto& m : matches) {
    if (m.distance < limit) {
      out.matches.push_back({m.query, m.train, static_cast<std::uint32_t>(m.distance)});
    }
  }
  return out;
}

std::vector<core::FrameMatches> MatchSequence(const std::vector<core::FrameFeatures>& frames,
                                              const MatchOptions& o,
                                              const core::ProgressFn& progress) {
  core::RequireValid(o);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const std::size_t first = k > static_cast<std::size_t>(o.window) ? k - o.window : 0;
    for (std::size_t j = first; j < k; ++j) pairs.emplace_back(j, k);
  }
  std::vector<core::FrameMatches> out(pairs.size());
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0}, done{0};
  auto worker = [&]() {
    for (std::size_t i = next++; i < pairs.size(); i = next++) {
      out[i] = MatchPair(frames[pairs[i].first], frames[pairs[i].second], o);
      if (progress) progress(++done, pairs.size());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return out;
}

}  // namespace headway::features
