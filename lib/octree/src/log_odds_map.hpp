#pragma once
#include <octomap/OcTree.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "headway/core/flat_map.hpp"

namespace headway::octree::internal {

// Each voxel's log-odds as OctoMap's updateNode leaves it, kept in blocks of 8 x 8 x 8 voxels
// found by a flat hash map instead of in the tree: a frame's update is a miss for each of its free
// keys and a hit for each occupied key (disjoint sets), applied in frame order, so every voxel sees
// the sequence of additions and clamps that updateNode applies to its leaf. Lazy updates never
// prune, so the tree's leaves are exactly these values; WriteTo() sets them once into an empty
// tree, and updateInnerOccupancy and prune then give the tree of eager updates (test; map.bt
// byte-identical on 7-Scenes and the simulated `small`). Inserting into the tree cost a search and
// a 16-level descent per key: on 7-Scenes the serial insertion took 4.7 s that way and 2.8 s with
// this map and the flat voxel accumulator (2026-12-18); a hash map of single voxels took a cache
// miss a key, blocks take one for eight keys in a row (the simulated hand-held sweep's serial
// insertion 14.0 -> 8.9 s, the same tree; docs/maps.md).
class LogOddsMap {
 public:
  explicit LogOddsMap(const octomap::OcTree& tree)
      : hit_(tree.getProbHitLog()),
        miss_(tree.getProbMissLog()),
        lo_(tree.getClampingThresMinLog()),
        hi_(tree.getClampingThresMaxLog()) {}
  LogOddsMap(const LogOddsMap&) = delete;  // last_ points into its own blocks
  LogOddsMap& operator=(const LogOddsMap&) = delete;
  LogOddsMap(LogOddsMap&&) noexcept = default;  // a deque's elements keep their addresses
  LogOddsMap& operator=(LogOddsMap&&) noexcept = default;

  // One scan's update (OctoMap's insertPointCloud after computeUpdate): a miss for each free
  // key, then a hit for each occupied key; the two sets are disjoint.
  void Apply(const std::vector<octomap::OcTreeKey>& free_keys,
             const std::vector<octomap::OcTreeKey>& occupied) {
    for (const auto& key : free_keys) Update(key, miss_);
    for (const auto& key : occupied) Update(key, hit_);
  }

  std::size_t size() const { return size_; }

  // Into a tree with no nodes yet, with the same probabilities and clamps.
  void WriteTo(octomap::OcTree& tree) const {
    block_of_.ForEach([&](std::uint64_t packed, const std::uint32_t& b) {
      const Block& block = blocks_[b - 1];
      const int bx = static_cast<int>(packed & 0xffff) << 3;
      const int by = static_cast<int>((packed >> 16) & 0xffff) << 3;
      const int bz = static_cast<int>(packed >> 32) << 3;
      for (int w = 0; w < 8; ++w) {
        for (std::uint64_t word = block.exists[w]; word != 0; word &= word - 1) {
          const int i = 64 * w + __builtin_ctzll(word);
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(bx | (i & 7)),
                                       static_cast<octomap::key_type>(by | ((i >> 3) & 7)),
                                       static_cast<octomap::key_type>(bz | (i >> 6)));
          tree.setNodeValue(key, block.log_odds[i], /*lazy_eval=*/true);
        }
      }
    });
  }

 private:
  // 8 x 8 x 8 voxels: a frame's free keys come along x, then y, then z (KeyBox::Keys), so eight
  // in a row share a block, found by one lookup, and lie side by side in it.
  struct Block {
    float log_odds[512] = {};      // a new OcTreeNode's is 0
    std::uint64_t exists[8] = {};  // one bit a voxel
  };

  // OccupancyOcTreeBase::updateNode and updateNodeLogOdds, in the same float arithmetic.
  void Update(const octomap::OcTreeKey& key, float delta) {
    const std::uint64_t packed = static_cast<std::uint64_t>(key[0] >> 3) |
                                 static_cast<std::uint64_t>(key[1] >> 3) << 16 |
                                 static_cast<std::uint64_t>(key[2] >> 3) << 32;
    if (last_ == nullptr || packed != last_packed_) {
      std::uint32_t& b = block_of_[packed];  // 0: new (blocks are numbered from 1)
      if (b == 0) {
        blocks_.emplace_back();
        b = static_cast<std::uint32_t>(blocks_.size());
      }
      last_ = &blocks_[b - 1];
      last_packed_ = packed;
    }
    const int i = (key[0] & 7) | (key[1] & 7) << 3 | (key[2] & 7) << 6;
    std::uint64_t& word = last_->exists[i >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    float& log_odds = last_->log_odds[i];
    if ((word & bit) != 0) {
      if ((delta >= 0 && log_odds >= hi_) || (delta <= 0 && log_odds <= lo_)) {
        return;  // updateNode's early abort
      }
    } else {
      word |= bit;
      ++size_;
    }
    log_odds += delta;
    if (log_odds < lo_) {
      log_odds = lo_;
    } else if (log_odds > hi_) {
      log_odds = hi_;
    }
  }

  float hit_, miss_, lo_, hi_;
  core::FlatMap<std::uint64_t, std::uint32_t, core::Mix64Hash> block_of_;
  std::deque<Block> blocks_;  // stable addresses as it grows
  Block* last_ = nullptr;     // the block of the last update
  std::uint64_t last_packed_ = 0;
  std::size_t size_ = 0;
};

}  // namespace headway::octree::internal
