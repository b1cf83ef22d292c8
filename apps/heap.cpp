#include "heap.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <thread>
#include <vector>

#include "headway/core/large_page_allocator.hpp"

namespace headway::apps {
namespace {

// Blocks from this size up are mapped by malloc on their own (M_MMAP_THRESHOLD, glibc's largest);
// smaller ones come from the heap.
constexpr std::size_t kMmapThreshold = std::size_t{32} << 20;

// Set by SetUpHeap, read by every allocation (atomic: a library's thread may allocate then).
std::atomic<bool> huge_pages_on{false};
bool HugePagesOn() { return huge_pages_on.load(std::memory_order_relaxed); }

// glibc gives each thread that allocates an arena of its own (up to 8 a core), whose first heap
// is a 64 MB region aligned to 64 MB (arena.c, HEAP_MAX_SIZE), mapped as it grows; an arena
// outlives its thread and goes to the next new thread. Creating them now, all at once, and
// advising their regions, gives the worker threads of every stage (extract, odometry, octree,
// OpenCV's and Ceres's pools) huge pages as glibc's own glibc.malloc.hugetlb=1 tunable does,
// which only the environment can set. Where the layout differs (another libc), the advice
// lands on a region it does not cover and fails, which changes nothing.
void AdviseThreadArenas() {
  constexpr std::uintptr_t kHeapMax = std::uintptr_t{64} << 20;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned count = std::min(2u * cores, 16u);
  std::mutex mutex;
  std::condition_variable all_started;
  unsigned started = 0;
  std::vector<std::thread> threads;
  for (unsigned i = 0; i < count; ++i) {
    threads.emplace_back([&] {
      void* volatile block = std::malloc(64);  // this thread's arena, new while all others live
      const auto heap = reinterpret_cast<std::uintptr_t>(block) & ~(kHeapMax - 1);
      std::unique_lock<std::mutex> lock(mutex);
      ++started;
      all_started.notify_all();
      all_started.wait(lock, [&] { return started == count; });
      lock.unlock();
      madvise(reinterpret_cast<void*>(heap), kHeapMax, MADV_HUGEPAGE);
      std::free(block);
    });
  }
  for (auto& t : threads) t.join();
}

// Blocks that malloc maps on their own come in 4 kB pages that each fault on first use: a roadway's
// survey stage wrote about 1 GB of such buffers (the cloud's points, their colours, the PLY file's
// bytes), 500 000 faults. Advised right after malloc maps them, before anything is written there,
// they fault in 2 MB at a time, as glibc's glibc.malloc.hugetlb=1 tunable would have them (which
// only the environment can set).
void* AdviseLarge(void* p, std::size_t bytes) {
  if (p != nullptr && bytes >= kMmapThreshold && HugePagesOn()) core::AdviseHugePages(p, bytes);
  return p;
}

}  // namespace

void SetUpHeap() {
  if (const char* off = std::getenv("HEADWAY_NO_HUGEPAGES"); off != nullptr && *off == '1') {
    return;
  }
  huge_pages_on.store(true, std::memory_order_relaxed);
  constexpr std::size_t kPad = std::size_t{64} << 20;            // heap grown in one step
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;  // x86-64 THP size
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThreshold));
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
  AdviseThreadArenas();
}

}  // namespace headway::apps

// The program's replaceable allocation functions: libstdc++'s own, malloc and free, plus the
// advice above for large blocks. Every form is replaced, so that new and delete pair up under a
// sanitizer's runtime too; the aligned forms stay the library's (aligned_alloc and free).
namespace {

void* NewBlock(std::size_t n) {
  for (;;) {
    if (void* p = std::malloc(n == 0 ? 1 : n)) return headway::apps::AdviseLarge(p, n);
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

void* operator new(std::size_t n) { return NewBlock(n); }
void* operator new[](std::size_t n) { return NewBlock(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return NewBlock(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return NewBlock(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
