#include "../../../lib/features/src/hamming.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace headway::features::internal {
namespace {

// Descriptors with few set bits, so that many distances tie: the tie rules are what differs
// most easily between a scalar and a vector scan.
std::vector<std::uint64_t> Descriptors(std::size_t n, int bits, std::mt19937_64& rng) {
  std::vector<std::uint64_t> w(n * kWords, 0);
  std::uniform_int_distribution<int> bit(0, 255);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < bits; ++k) {
      const int b = bit(rng);
      w[i * kWords + b / 64] |= std::uint64_t{1} << (b % 64);
    }
  }
  return w;
}

TEST(Hamming, PortableScanIsTheBruteForceDefinition) {
  std::mt19937_64 rng(3);
  const auto a = Descriptors(40, 128, rng), b = Descriptors(33, 128, rng);
  Nearest n;
  ScanDistancesPortable(a.data(), 40, b.data(), 33, n);
  for (std::size_t i = 0; i < 40; ++i) {
    std::vector<int> d;
    for (std::size_t j = 0; j < 33; ++j) {
      int s = 0;
      for (int w = 0; w < kWords; ++w) s += __builtin_popcountll(a[i * 4 + w] ^ b[j * 4 + w]);
      d.push_back(s);
    }
    const auto best = std::min_element(d.begin(), d.end());  // the first of equal minima
    EXPECT_EQ(n.row_best[i], *best);
    EXPECT_EQ(n.row_arg[i], best - d.begin());
    std::vector<int> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(n.row_second[i], sorted[1]);
  }
}

TEST(Hamming, VectorScanGivesThePortableScansNumbers) {
  if (!HasVectorPopcount()) GTEST_SKIP() << "this CPU has no AVX-512 VPOPCNTDQ";
  std::mt19937_64 rng(7);
  // Sizes around the 8-lane blocks (empty, one, partial and whole blocks), dense and sparse bits.
  for (const std::size_t na : {0, 1, 5, 64, 301}) {
    for (const std::size_t nb : {0, 1, 2, 7, 8, 9, 16, 500}) {
      for (const int bits : {3, 20, 128}) {
        const auto a = Descriptors(na, bits, rng), b = Descriptors(nb, bits, rng);
        Nearest p, v;
        ScanDistancesPortable(a.data(), na, b.data(), nb, p);
        ScanDistancesAvx512(a.data(), na, b.data(), nb, v);
        SCOPED_TRACE(testing::Message() << na << " x " << nb << ", " << bits << " bits");
        EXPECT_EQ(v.row_best, p.row_best);
        EXPECT_EQ(v.row_second, p.row_second);
        EXPECT_EQ(v.row_arg, p.row_arg);
        EXPECT_EQ(v.col_best, p.col_best);
        EXPECT_EQ(v.col_arg, p.col_arg);
      }
    }
  }
}

}  // namespace
}  // namespace headway::features::internal
