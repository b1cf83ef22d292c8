#pragma once
// Calls of f(i) for i in [0, n) shared among threads, each index once: for loops whose
// iterations are independent and write only their own results (outputs then do not depend on
// the thread count). The first exception a call throws is rethrown after all threads stop.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace headway::core {

// `threads` 0: every core. Indices go out in blocks of `block`.
template <typename F>
void ParallelFor(std::size_t n, unsigned threads, std::size_t block, F&& f) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  block = std::max<std::size_t>(1, block);
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, (n + block - 1) / block));
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(std::max(1u, threads));
  auto work = [&](unsigned t) {
    try {
      for (std::size_t begin = next.fetch_add(block); begin < n; begin = next.fetch_add(block)) {
        const std::size_t end = std::min(n, begin + block);
        for (std::size_t i = begin; i < end; ++i) f(i);
      }
    } catch (...) {
      errors[t] = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace headway::core
