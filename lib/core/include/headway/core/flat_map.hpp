#pragma once
// An open-addressing hash map (linear probing, power-of-two capacity, at most 3/4 full) for
// per-voxel accumulators and sets: many small keys inserted and never erased, where
// std::unordered_map's node per entry and pointer chase per lookup cost more than the update
// itself (the 7-Scenes octree: 12.8 % of its samples in the cloud's unordered_map alone).
//
// Contract: Hash maps a key to 64 well-mixed bits; keys compare with ==. Entries are never
// removed; references stay valid until the next insertion of a new key. Iteration order is the
// slots' and depends on the capacity history, so callers that need an order sort.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "headway/core/large_page_allocator.hpp"

namespace headway::core {

// splitmix64's finaliser: spreads packed indices over all 64 bits.
inline std::uint64_t Mix64(std::uint64_t h) {
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

// Hash of keys already packed into 64 bits.
struct Mix64Hash {
  std::size_t operator()(std::uint64_t k) const { return static_cast<std::size_t>(Mix64(k)); }
};

template <typename Key, typename Value, typename Hash>
class FlatMap {
 public:
  explicit FlatMap(std::size_t expected = 0) { Rehash(CapacityFor(expected)); }

  // The value of `key`, value-initialised on first use.
  Value& operator[](const Key& key) { return *Emplace(key).first; }

  // True when `key` was not in the map (it is now, with a value-initialised value).
  bool Insert(const Key& key) { return Emplace(key).second; }

  // The value of `key`, or null when it is not in the map.
  const Value* Find(const Key& key) const {
    for (std::size_t i = hash_(key) & mask_; used_[i]; i = (i + 1) & mask_) {
      if (slots_[i].first == key) return &slots_[i].second;
    }
    return nullptr;
  }

  std::size_t size() const { return size_; }

  // Room for `n` entries without a rehash, so that Home() stays valid while they are added.
  void Reserve(std::size_t n) {
    if (4 * n > 3 * slots_.size()) Rehash(CapacityFor(n));
  }
  std::size_t capacity() const { return slots_.size(); }  // slots, a power of two
  // The slot a key's probe starts at: keys visited in this order walk the table forwards.
  std::size_t Home(const Key& key) const { return hash_(key) & mask_; }

  // A hint that `slot` (a Home) is looked up soon: its entry and flag fetched into the cache.
  void Prefetch(std::size_t slot) const {
    __builtin_prefetch(&slots_[slot & mask_]);
    __builtin_prefetch(&used_[slot & mask_]);
  }

  // Calls f(key, value) for every entry, in slot order.
  template <typename F>
  void ForEach(F&& f) const {
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      if (used_[i]) f(slots_[i].first, slots_[i].second);
    }
  }

 private:
  std::pair<Value*, bool> Emplace(const Key& key) {
    if (4 * (size_ + 1) > 3 * slots_.size()) Rehash(2 * slots_.size());
    std::size_t i = hash_(key) & mask_;
    while (used_[i]) {
      if (slots_[i].first == key) return {&slots_[i].second, false};
      i = (i + 1) & mask_;
    }
    used_[i] = 1;
    slots_[i] = {key, Value{}};
    ++size_;
    return {&slots_[i].second, true};
  }
  static std::size_t CapacityFor(std::size_t n) {
    std::size_t c = 16;
    while (3 * c < 4 * n) c *= 2;
    return c;
  }
  void Rehash(std::size_t capacity) {
    Slots old_slots(capacity);
    Flags old_used(capacity, 0);
    old_slots.swap(slots_);
    old_used.swap(used_);
    mask_ = capacity - 1;
    for (std::size_t i = 0; i < old_slots.size(); ++i) {
      if (!old_used[i]) continue;
      std::size_t j = hash_(old_slots[i].first) & mask_;
      while (used_[j]) j = (j + 1) & mask_;
      used_[j] = 1;
      slots_[j] = std::move(old_slots[i]);
    }
  }

  // Tables of millions of slots (the octree's voxels) on huge pages (large_page_allocator.hpp).
  using Slots = LargeVector<std::pair<Key, Value>>;
  using Flags = LargeVector<std::uint8_t>;
  Hash hash_{};
  Slots slots_;
  Flags used_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace headway::core
