#include "headway/core/flat_map.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace headway::core {
namespace {

// The same contents as std::map under the same insertions, across many rehashes, including
// keys that collide in their home slot.
TEST(FlatMap, HoldsWhatStdMapHolds) {
  std::mt19937_64 rng(4);
  FlatMap<std::uint64_t, int, Mix64Hash> flat;
  std::map<std::uint64_t, int> reference;
  for (int k = 0; k < 200000; ++k) {
    // A narrow range: keys repeat, so values accumulate and Insert reports both outcomes.
    const std::uint64_t key = rng() % 50000;
    const bool fresh = reference.count(key) == 0;
    if (k % 3 == 0) {
      EXPECT_EQ(flat.Insert(key), fresh);
      reference[key];
    } else {
      flat[key] += k % 7;
      reference[key] += k % 7;
    }
  }
  ASSERT_EQ(flat.size(), reference.size());
  std::size_t visited = 0;
  flat.ForEach([&](std::uint64_t key, int value) {
    ++visited;
    const auto it = reference.find(key);
    ASSERT_NE(it, reference.end());
    EXPECT_EQ(value, it->second);
  });
  EXPECT_EQ(visited, reference.size());
}

// Reserve keeps Home() valid while that many keys are added: no rehash moves them.
TEST(FlatMap, ReserveFixesHomeSlots) {
  FlatMap<std::uint64_t, int, Mix64Hash> flat;
  flat.Reserve(1000);
  std::vector<std::size_t> home;
  for (std::uint64_t key = 0; key < 1000; ++key) home.push_back(flat.Home(key));
  for (std::uint64_t key = 0; key < 1000; ++key) flat[key] = 1;
  for (std::uint64_t key = 0; key < 1000; ++key) EXPECT_EQ(flat.Home(key), home[key]);
}

}  // namespace
}  // namespace headway::core
