#pragma once
// A vocabulary tree of binary (ORB) descriptors for bag-of-words place recognition
// (Nister & Stewenius 2006; Galvez-Lopez & Tardos 2012): `branching` children per node,
// `levels` levels, leaves are words with an inverse-document-frequency weight.

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "headway/core/features.hpp"

namespace headway::core {

struct VocabularyNode {
  Descriptor centroid{};          // bitwise majority of its descriptors
  std::int32_t first_child = -1;  // index of the first of `branching` children; -1 for a leaf
  std::int32_t word = -1;         // word id of a leaf
};

// Sparse L1-normalised tf-idf vector: (word, weight) pairs in increasing word order. A sorted
// array rather than a std::map: loop detection scores every keyframe against every earlier one,
// and walking two maps in step was 28 % of `loopclose` on 7-Scenes.
using BowVector = std::vector<std::pair<std::int32_t, float>>;

struct Vocabulary {
  int branching = 0;
  int levels = 0;
  std::vector<VocabularyNode> nodes;  // nodes[0] is the root
  std::vector<float> idf;             // per word

  bool empty() const { return nodes.empty(); }
  std::size_t words() const { return idf.size(); }
  // Word of a descriptor: descend by Hamming distance to the children's centroids.
  std::int32_t WordOf(const Descriptor& d) const;
  BowVector Transform(const std::vector<Keypoint>& keypoints) const;
};

// DBoW2's L1 score in [0, 1]: 1 - |a - b|_1 / 2 for L1-normalised vectors, i.e. half the sum,
// over the words both hold (in increasing word order), of BowSharedTerm of their weights.
double BowScore(const BowVector& a, const BowVector& b);
inline float BowSharedTerm(float a, float b) { return std::abs(a) + std::abs(b) - std::abs(a - b); }

int Hamming(const Descriptor& a, const Descriptor& b);

}  // namespace headway::core
