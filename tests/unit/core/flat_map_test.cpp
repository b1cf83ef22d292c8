#include "headway/core/flat_map.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <random>
#include <vector>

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

// Large allocations are mapped 2 MB-aligned and keep what is written through reallocations;
// small ones come from the ordinary heap; a FlatMap of a million keys (32 MB of slots) on them
// holds every value.
TEST(LargePageAllocator, LargeTablesAreAlignedAndKeepTheirContents) {
  using Allocator = LargePageAllocator<std::uint64_t>;
  std::vector<std::uint64_t, Allocator> large(std::size_t{1} << 20);  // 8 MB
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % Allocator::kPage, 0u);
  for (std::size_t i = 0; i < large.size(); ++i) large[i] = 3 * i + 1;
  large.resize(std::size_t{3} << 20, 7);  // reallocated: copied into a new mapping
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % Allocator::kPage, 0u);
  for (std::size_t i = 0; i < (std::size_t{1} << 20); ++i) ASSERT_EQ(large[i], 3 * i + 1);
  EXPECT_EQ(large.back(), 7u);
  std::vector<std::uint64_t, Allocator> small(100, 5);
  EXPECT_EQ(small[99], 5u);

  FlatMap<std::uint64_t, std::uint64_t, Mix64Hash> flat;
  for (std::uint64_t key = 0; key < 1000000; ++key) flat[key * 7919] = key;
  EXPECT_GE(flat.capacity() * sizeof(std::pair<std::uint64_t, std::uint64_t>),
            Allocator::kLargeBytes);
  std::size_t wrong = 0;
  flat.ForEach([&](std::uint64_t key, std::uint64_t value) { wrong += key != value * 7919; });
  EXPECT_EQ(flat.size(), 1000000u);
  EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace headway::core
