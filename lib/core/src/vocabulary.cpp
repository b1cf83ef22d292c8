#include "headway/core/vocabulary.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace headway::core {

// The POPCNT instruction where the processor has it (a libgcc call per word otherwise: 6 % of
// `loopclose` on 7-Scenes, descending the vocabulary tree).
__attribute__((target_clones("popcnt", "default"))) int Hamming(const Descriptor& a,
                                                                const Descriptor& b) {
  int d = 0;
  for (std::size_t i = 0; i < a.size(); i += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a.data() + i, 8);
    std::memcpy(&y, b.data() + i, 8);
    d += __builtin_popcountll(x ^ y);
  }
  return d;
}

std::int32_t Vocabulary::WordOf(const Descriptor& d) const {
  std::int32_t node = 0;
  while (nodes[static_cast<std::size_t>(node)].first_child >= 0) {
    const std::int32_t first = nodes[static_cast<std::size_t>(node)].first_child;
    std::int32_t best = first;
    int best_d = 1 << 30;
    for (int c = 0; c < branching; ++c) {
      const auto idx = static_cast<std::size_t>(first + c);
      if (idx >= nodes.size()) break;
      const int dist = Hamming(d, nodes[idx].centroid);
      if (dist < best_d) {
        best_d = dist;
        best = first + c;
      }
    }
    node = best;
  }
  return nodes[static_cast<std::size_t>(node)].word;
}

BowVector Vocabulary::Transform(const std::vector<Keypoint>& keypoints) const {
  BowVector v;
  if (empty() || keypoints.empty()) return v;
  std::vector<std::int32_t> words;
  words.reserve(keypoints.size());
  for (const auto& k : keypoints) {
    const std::int32_t w = WordOf(k.descriptor);
    if (w >= 0) words.push_back(w);
  }
  std::sort(words.begin(), words.end());
  // A word's weight is its idf added once per keypoint (equal addends: any order sums alike).
  for (const std::int32_t w : words) {
    if (v.empty() || v.back().first != w) v.emplace_back(w, 0.0f);
    v.back().second += idf[static_cast<std::size_t>(w)];
  }
  double total = 0.0;
  for (const auto& [w, x] : v) total += x;
  if (total > 0) {
    for (auto& [w, x] : v) x = static_cast<float>(x / total);
  }
  return v;
}

double BowScore(const BowVector& a, const BowVector& b) {
  // |a - b|_1 = 2 - sum over shared words of (|a| + |b| - |a - b|), for L1-normalised a, b.
  double shared = 0.0;
  auto ia = a.begin();
  auto ib = b.begin();
  while (ia != a.end() && ib != b.end()) {
    if (ia->first < ib->first) {
      ++ia;
    } else if (ib->first < ia->first) {
      ++ib;
    } else {
      shared += BowSharedTerm(ia->second, ib->second);
      ++ia;
      ++ib;
    }
  }
  return 0.5 * shared;
}

}  // namespace headway::core
