#pragma once
// The brute-force Hamming scan behind MatchPair: for every descriptor of `a` its best and second
// best distance over `b`, and for every descriptor of `b` its best row of `a`. Descriptors are
// 256-bit ORB strings stored as four 64-bit words each. Ties go to the lowest index, as
// cv::BFMatcher's. Two implementations that give the same numbers: a portable one (the popcount
// instruction where the CPU has it) and one on AVX-512 VPOPCNTDQ, eight distances per
// instruction; ScanDistances picks the second when the CPU has it.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace headway::features::internal {

constexpr int kWords = 4;  // a 256-bit ORB descriptor as four 64-bit words

struct Nearest {
  std::vector<int> row_best, row_arg, row_second;  // per element of a (257 and -1: none)
  std::vector<int> col_best, col_arg;              // per element of b (257 and -1: none)
};

// a: na * kWords words, b: nb * kWords words.
void ScanDistancesPortable(const std::uint64_t* a, std::size_t na, const std::uint64_t* b,
                           std::size_t nb, Nearest& n);
// Precondition: HasVectorPopcount().
void ScanDistancesAvx512(const std::uint64_t* a, std::size_t na, const std::uint64_t* b,
                         std::size_t nb, Nearest& n);
bool HasVectorPopcount();

inline void ScanDistances(const std::uint64_t* a, std::size_t na, const std::uint64_t* b,
                          std::size_t nb, Nearest& n) {
  if (HasVectorPopcount()) {
    ScanDistancesAvx512(a, na, b, nb, n);
  } else {
    ScanDistancesPortable(a, na, b, nb, n);
  }
}

}  // namespace headway::features::internal
