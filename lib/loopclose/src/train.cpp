#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "headway/loopclose/loopclose.hpp"

namespace headway::loopclose {
namespace {

core::Descriptor Majority(const std::vector<const core::Descriptor*>& members) {
  std::array<int, 256> ones{};
  for (const auto* d : members) {
    for (int bit = 0; bit < 256; ++bit) ones[bit] += ((*d)[bit / 8] >> (bit % 8)) & 1;
  }
  core::Descriptor out{};
  for (int bit = 0; bit < 256; ++bit) {
    if (2 * ones[bit] > static_cast<int>(members.size()))
      out[bit / 8] |= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  return out;
}

class Trainer {
 public:
  Trainer(const TrainOptions& o, core::Vocabulary& v) : o_(o), v_(v), rng_(o.seed) {}

  // Splits `members` under node `index` at depth `level`.
  void Split(std::size_t index, const std::vector<const core::Descriptor*>& members, int level) {
    if (level == o_.levels || members.size() <= static_cast<std::size_t>(o_.branching)) {
      v_.nodes[index].word = static_cast<std::int32_t>(words_++);
      return;
    }
    const int k = o_.branching;
    // k-means++ seeding by Hamming distance.
    std::vector<core::Descriptor> centres{*members[rng_() % members.size()]};
    std::vector<double> d2(members.size());
    while (static_cast<int>(centres.size()) < k) {
      double total = 0.0;
      for (std::size_t i = 0; i < members.size(); ++i) {
        int best = 1 << 30;
        for (const auto& c : centres) best = std::min(best, core::Hamming(*members[i], c));
        d2[i] = static_cast<double>(best) * best;
        total += d2[i];
      }
      if (total <= 0) break;
      double pick = std::uniform_real_distribution<double>(0.0, total)(rng_);
      std::size_t chosen = 0;
      for (; chosen + 1 < members.size() && pick > d2[chosen]; ++chosen) pick -= d2[chosen];
      centres.push_back(*members[chosen]);
    }
    while (static_cast<int>(centres.size()) < k) centres.push_back(centres.back());
    std::vector<std::vector<const core::Descriptor*>> groups(static_cast<std::size_t>(k));
    for (int it = 0; it < o_.iterations; ++it) {
      for (auto& g : groups) g.clear();
      for (const auto* d : members) {
        int best = 0, best_d = 1 << 30;
        for (int c = 0; c < k; ++c) {
          const int dist = core::Hamming(*d, centres[static_cast<std::size_t>(c)]);
          if (dist < best_d) best_d = dist, best = c;
        }
        groups[static_cast<std::size_t>(best)].push_back(d);
      }
      for (int c = 0; c < k; ++c) {
        if (!groups[static_cast<std::size_t>(c)].empty()) {
          centres[static_cast<std::size_t>(c)] = Majority(groups[static_cast<std::size_t>(c)]);
        }
      }
    }
    const std::size_t first = v_.nodes.size();
    v_.nodes[index].first_child = static_cast<std::int32_t>(first);
    v_.nodes.resize(first + static_cast<std::size_t>(k));
    for (int c = 0; c < k; ++c)
      v_.nodes[first + static_cast<std::size_t>(c)].centroid = centres[static_cast<std::size_t>(c)];
    for (int c = 0; c < k; ++c)
      Split(first + static_cast<std::size_t>(c), groups[static_cast<std::size_t>(c)], level + 1);
  }

  std::size_t words() const { return words_; }

 private:
  const TrainOptions& o_;
  core::Vocabulary& v_;
  std::mt19937_64 rng_;
  std::size_t words_ = 0;
};

}  // namespace

core::Vocabulary TrainVocabulary(const std::vector<core::FrameFeatures>& frames,
                                 const TrainOptions& o) {
  core::Vocabulary v;
  v.branching = o.branching;
  v.levels = o.levels;
  std::mt19937_64 rng(o.seed);
  std::vector<const core::Descriptor*> sample;
  for (const auto& f : frames) {
    std::vector<std::size_t> idx(f.keypoints.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::shuffle(idx.begin(), idx.end(), rng);
    for (std::size_t i = 0; i < idx.size() && static_cast<int>(i) < o.descriptors_per_frame; ++i) {
      sample.push_back(&f.keypoints[idx[i]].descriptor);
    }
  }
  if (sample.empty()) throw std::invalid_argument("no descriptors to train a vocabulary on");
  v.nodes.emplace_back();
  v.nodes[0].centroid = Majority(sample);
  Trainer trainer(o, v);
  trainer.Split(0, sample, 0);
  // idf = log(N / n_w) over frames as documents.
  std::vector<int> containing(trainer.words(), 0);
  v.idf.assign(trainer.words(), 0.0f);
  for (const auto& f : frames) {
    std::set<std::int32_t> seen;
    for (const auto& k : f.keypoints) seen.insert(v.WordOf(k.descriptor));
    for (auto w : seen) ++containing[static_cast<std::size_t>(w)];
  }
  const double n = static_cast<double>(frames.size());
  for (std::size_t w = 0; w < v.idf.size(); ++w) {
    v.idf[w] = static_cast<float>(std::log(n / std::max(1, containing[w])));
  }
  return v;
}

}  // namespace headway::loopclose
