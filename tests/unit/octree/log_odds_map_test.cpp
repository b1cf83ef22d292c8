#include "../../../lib/octree/src/log_odds_map.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

namespace headway::octree::internal {
namespace {

std::string FullTree(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.write(out);  // log-odds of every node, not the binary map's two bits
  return out.str();
}

// Scans applied through the map and written once give the tree that eager updateNode calls give,
// node for node and value for value: clamping, the early abort at a clamp, pruning included.
TEST(LogOddsMap, GivesTheTreeOfEagerUpdates) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    // A 12-voxel cube: voxels are hit and missed many times, reach both clamps and leave them,
    // and whole octants end up alike (pruned).
    std::uniform_int_distribution<int> coord(32760, 32771), share(0, 99);
    octomap::OcTree eager(0.05), mapped(0.05);
    for (octomap::OcTree* t : {&eager, &mapped}) {
      t->setProbHit(0.7);
      t->setProbMiss(0.4);
      t->setClampingThresMin(0.12);
      t->setClampingThresMax(0.97);
    }
    LogOddsMap map(mapped);
    for (int scan = 0; scan < 60; ++scan) {
      octomap::KeySet occupied, free_set;
      const int hits = share(rng) < 50 ? 20 : 200;  // some scans mostly hit, some mostly miss
      for (int k = 0; k < 400; ++k) {
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(coord(rng)),
                                     static_cast<octomap::key_type>(coord(rng)),
                                     static_cast<octomap::key_type>(coord(rng)));
        if (k < hits) {
          occupied.insert(key);
        } else if (!occupied.count(key)) {
          free_set.insert(key);
        }
      }
      const std::vector<octomap::OcTreeKey> free_keys(free_set.begin(), free_set.end());
      for (const auto& key : free_keys) eager.updateNode(key, false);
      for (const auto& key : occupied) eager.updateNode(key, true);
      map.Apply(free_keys, std::vector<octomap::OcTreeKey>(occupied.begin(), occupied.end()));
    }
    map.WriteTo(mapped);
    mapped.updateInnerOccupancy();
    mapped.prune();
    eager.prune();  // eager updates prune on their paths only
    EXPECT_GT(map.size(), 1000u);
    EXPECT_EQ(mapped.size(), eager.size()) << "seed " << seed;
    EXPECT_EQ(FullTree(mapped), FullTree(eager)) << "seed " << seed;
  }
}

}  // namespace
}  // namespace headway::octree::internal
