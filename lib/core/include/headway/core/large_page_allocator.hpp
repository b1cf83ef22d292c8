#pragma once
// An allocator for large tables probed at random (the octree's voxel maps, tens to hundreds of
// MB): an allocation of at least kLargeBytes is mapped on its own, aligned to 2 MB and marked
// for transparent huge pages (madvise MADV_HUGEPAGE, a hint the kernel may ignore), so that a
// probe costs a cache miss but rarely a TLB miss as well, and the table faults in 2 MB at a time
// instead of 4 kB (on this project's virtual machines each fault costs about 15 us). Smaller
// allocations go to std::allocator. Contents are whatever the container writes: this changes
// where the memory is, not what is in it.

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <vector>

namespace headway::core {

// The same hint for memory another allocator mapped (a large std::vector's fresh buffer, before
// it is first written): the whole 2 MB pages inside [p, p + bytes) fault in as huge pages.
inline void AdviseHugePages(void* p, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

template <typename T>
class LargePageAllocator {
 public:
  using value_type = T;
  // From two huge pages up, so that rounding up to whole pages wastes at most a third; smaller
  // tables (an odometry frame's voxel set, a few hundred kB) stay on the ordinary heap, which
  // reuses freed memory without a fault.
  static constexpr std::size_t kLargeBytes = std::size_t{4} << 20;
  static constexpr std::size_t kPage = std::size_t{2} << 20;  // x86-64's transparent huge page

  LargePageAllocator() noexcept = default;
  template <typename U>
  LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargeBytes) return std::allocator<T>().allocate(n);
    const std::size_t size = RoundUp(bytes);
    // Over-map by a page, keep the 2 MB-aligned part, return the slack on either side.
    void* raw =
        ::mmap(nullptr, size + kPage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (start + kPage - 1) & ~(std::uintptr_t{kPage} - 1);
    if (aligned > start) ::munmap(raw, aligned - start);
    const std::uintptr_t tail = start + size + kPage - (aligned + size);
    if (tail > 0) ::munmap(reinterpret_cast<void*>(aligned + size), tail);
    ::madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);
    return reinterpret_cast<T*>(aligned);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargeBytes) {
      std::allocator<T>().deallocate(p, n);
      return;
    }
    ::munmap(p, RoundUp(bytes));
  }

  template <typename U>
  bool operator==(const LargePageAllocator<U>&) const noexcept {
    return true;
  }
  template <typename U>
  bool operator!=(const LargePageAllocator<U>&) const noexcept {
    return false;
  }

 private:
  static std::size_t RoundUp(std::size_t bytes) { return (bytes + kPage - 1) & ~(kPage - 1); }
};

// A vector of such a table's elements.
template <typename T>
using LargeVector = std::vector<T, LargePageAllocator<T>>;

}  // namespace headway::core
