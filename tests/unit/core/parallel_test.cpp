#include "headway/core/parallel.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace headway::core {
namespace {

// Every index is called exactly once, whatever the thread count and block size, with nothing for
// an empty range; an exception from a call reaches the caller after the threads stop.
TEST(ParallelFor, CallsEachIndexOnceAndRethrows) {
  for (const unsigned threads : {0u, 1u, 2u, 7u}) {
    for (const std::size_t block : {std::size_t{1}, std::size_t{3}, std::size_t{4096}}) {
      std::vector<int> calls(10007, 0);
      ParallelFor(calls.size(), threads, block, [&](std::size_t i) { ++calls[i]; });
      for (std::size_t i = 0; i < calls.size(); ++i) ASSERT_EQ(calls[i], 1) << i;
    }
  }
  int none = 0;
  ParallelFor(0, 2, 1, [&](std::size_t) { ++none; });
  EXPECT_EQ(none, 0);
  EXPECT_THROW(ParallelFor(1000, 2, 7,
                           [](std::size_t i) {
                             if (i == 500) throw std::runtime_error("index 500");
                           }),
               std::runtime_error);
}

}  // namespace
}  // namespace headway::core
