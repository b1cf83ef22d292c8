#include "heap.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace headway::apps {

void SetUpHeap() {
  if (const char* off = std::getenv("HEADWAY_NO_HUGEPAGES"); off != nullptr && *off == '1') {
    return;
  }
  constexpr std::size_t kPad = std::size_t{64} << 20;            // heap grown in one step
  constexpr int kMmapThreshold = 32 << 20;                       // smaller blocks from the heap
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;  // x86-64 THP size
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TOP_PAD, static_cast<int>(kPad));
  // Grow the heap now (a block larger than what is left at its top), so that the region the
  // next allocations use exists and can be advised. volatile: the compiler may not drop the pair.
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  void* volatile block = std::malloc(std::size_t{1} << 20);
  std::free(block);
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t lo = (before + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t hi = after & ~(kHugePage - 1);
  // Advice only: where THP is off or the call fails, the heap simply keeps 4 KB pages.
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace headway::apps
