#pragma once
#include <octomap/OcTree.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "headway/core/flat_map.hpp"

namespace headway::octree::internal {

// Each voxel's log-odds as OctoMap's updateNode leaves it, kept in a flat hash map instead of the
// tree: a frame's update is a miss for each of its free keys and a hit for each occupied key
// (disjoint sets), applied in frame order, so every voxel sees the sequence of additions and
// clamps that updateNode applies to its leaf. Lazy updates never prune, so the tree's leaves are
// exactly these values; WriteTo() sets them once into an empty tree, and updateInnerOccupancy and
// prune then give the tree of eager updates (test; map.bt byte-identical on 7-Scenes and the
// simulated `small`). Inserting into the tree cost a search and a 16-level descent per key: on
// 7-Scenes the serial insertion took 4.7 s that way and 2.8 s with this map and the flat voxel
// accumulator (2026-12-18).
class LogOddsMap {
 public:
  explicit LogOddsMap(const octomap::OcTree& tree)
      : hit_(tree.getProbHitLog()),
        miss_(tree.getProbMissLog()),
        lo_(tree.getClampingThresMinLog()),
        hi_(tree.getClampingThresMaxLog()) {}

  // One scan's update (OctoMap's insertPointCloud after computeUpdate): a miss for each free
  // key, then a hit for each occupied key; the two sets are disjoint.
  void Apply(const std::vector<octomap::OcTreeKey>& free_keys, const octomap::KeySet& occupied) {
    for (const auto& key : free_keys) Update(key, miss_);
    for (const auto& key : occupied) Update(key, hit_);
  }

  std::size_t size() const { return values_.size(); }

  // Into a tree with no nodes yet, with the same probabilities and clamps.
  void WriteTo(octomap::OcTree& tree) const {
    values_.ForEach([&](std::uint64_t packed, const Leaf& leaf) {
      const octomap::OcTreeKey key(static_cast<octomap::key_type>(packed & 0xffff),
                                   static_cast<octomap::key_type>((packed >> 16) & 0xffff),
                                   static_cast<octomap::key_type>(packed >> 32));
      tree.setNodeValue(key, leaf.log_odds, /*lazy_eval=*/true);
    });
  }

 private:
  struct Leaf {
    float log_odds = 0.0f;  // a new OcTreeNode's
    bool exists = false;
  };

  // OccupancyOcTreeBase::updateNode and updateNodeLogOdds, in the same float arithmetic.
  void Update(const octomap::OcTreeKey& key, float delta) {
    Leaf& leaf =
        values_[static_cast<std::uint64_t>(key[0]) | static_cast<std::uint64_t>(key[1]) << 16 |
                static_cast<std::uint64_t>(key[2]) << 32];
    if (leaf.exists &&
        ((delta >= 0 && leaf.log_odds >= hi_) || (delta <= 0 && leaf.log_odds <= lo_))) {
      return;  // updateNode's early abort
    }
    leaf.exists = true;
    leaf.log_odds += delta;
    if (leaf.log_odds < lo_) {
      leaf.log_odds = lo_;
    } else if (leaf.log_odds > hi_) {
      leaf.log_odds = hi_;
    }
  }

  float hit_, miss_, lo_, hi_;
  core::FlatMap<std::uint64_t, Leaf, core::Mix64Hash> values_;
};

}  // namespace headway::octree::internal
