#pragma once
// Runs a job per frame on worker threads, frames taken in order by whichever thread is free.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace headway::features::internal {

inline int WorkerThreads(int requested) {
  return requested > 0 ? requested
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

// make_job() is called once per thread (per-thread state such as an ORB detector) and returns
// a callable job(i) run for each i in [0, count). The first exception stops the pool and is
// rethrown here.
template <typename MakeJob>
void ForEachFrame(std::size_t count, int threads, const MakeJob& make_job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    try {
      auto job = make_job();
      for (std::size_t i = next++; i < count; i = next++) job(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace headway::features::internal
