#include "hamming.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>

namespace headway::features::internal {
namespace {

void Reset(std::size_t na, std::size_t nb, Nearest& n) {
  n.row_best.assign(na, 257);
  n.row_second.assign(na, 257);
  n.row_arg.assign(na, -1);
  n.col_best.assign(nb, 257);
  n.col_arg.assign(nb, -1);
}

}  // namespace

__attribute__((target_clones("popcnt", "default"))) void ScanDistancesPortable(
    const std::uint64_t* a, std::size_t na, const std::uint64_t* b, std::size_t nb, Nearest& n) {
  Reset(na, nb, n);
  for (std::size_t i = 0; i < na; ++i) {
    const std::uint64_t* x = a + i * kWords;
    int best = 257, second = 257, arg = -1;
    for (std::size_t j = 0; j < nb; ++j) {
      const std::uint64_t* y = b + j * kWords;
      const int d = __builtin_popcountll(x[0] ^ y[0]) + __builtin_popcountll(x[1] ^ y[1]) +
                    __builtin_popcountll(x[2] ^ y[2]) + __builtin_popcountll(x[3] ^ y[3]);
      if (d < best) {
        second = best;
        best = d;
        arg = static_cast<int>(j);
      } else if (d < second) {
        second = d;
      }
      if (d < n.col_best[j]) {
        n.col_best[j] = d;
        n.col_arg[j] = static_cast<int>(i);
      }
    }
    n.row_best[i] = best;
    n.row_second[i] = second;
    n.row_arg[i] = arg;
  }
}

bool HasVectorPopcount() {
  static const bool has =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vpopcntdq");
  return has;
}

// Eight elements of b per step, one per 64-bit lane: b's words are first laid out word-major
// (all first words, then all second words, ...), padded to a multiple of 8. Each lane keeps the
// best and second best it has seen of the row and where (strict comparisons, so the earliest
// index within the lane); the lanes are merged at the row's end, the lowest index winning ties.
// Column minima are updated eight at a time, strictly, in row order: the earliest row wins.
__attribute__((target("avx512f,avx512vpopcntdq"))) void ScanDistancesAvx512(
    const std::uint64_t* a, std::size_t na, const std::uint64_t* b, std::size_t nb, Nearest& n) {
  Reset(na, nb, n);
  if (na == 0 || nb == 0) return;
  const std::size_t blocks = (nb + 7) / 8, padded = blocks * 8;
  std::vector<std::uint64_t> bt(kWords * padded, 0);
  for (std::size_t j = 0; j < nb; ++j) {
    for (int w = 0; w < kWords; ++w) bt[w * padded + j] = b[j * kWords + w];
  }
  std::vector<std::int64_t> col_best(padded, 257), col_arg(padded, -1);
  const __mmask8 tail =
      nb % 8 == 0 ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << (nb % 8)) - 1);
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const __m512i eight = _mm512_set1_epi64(8);
  for (std::size_t i = 0; i < na; ++i) {
    const std::uint64_t* x = a + i * kWords;
    const __m512i x0 = _mm512_set1_epi64(static_cast<long long>(x[0]));
    const __m512i x1 = _mm512_set1_epi64(static_cast<long long>(x[1]));
    const __m512i x2 = _mm512_set1_epi64(static_cast<long long>(x[2]));
    const __m512i x3 = _mm512_set1_epi64(static_cast<long long>(x[3]));
    const __m512i row = _mm512_set1_epi64(static_cast<long long>(i));
    __m512i best = _mm512_set1_epi64(257), second = best, arg = _mm512_set1_epi64(-1);
    __m512i index = lane;
    for (std::size_t k = 0; k < blocks; ++k) {
      const std::size_t j = 8 * k;
      const __mmask8 valid = k + 1 == blocks ? tail : static_cast<__mmask8>(0xFF);
      __m512i d = _mm512_popcnt_epi64(_mm512_xor_si512(x0, _mm512_loadu_si512(&bt[j])));
      d = _mm512_add_epi64(
          d, _mm512_popcnt_epi64(_mm512_xor_si512(x1, _mm512_loadu_si512(&bt[padded + j]))));
      d = _mm512_add_epi64(
          d, _mm512_popcnt_epi64(_mm512_xor_si512(x2, _mm512_loadu_si512(&bt[2 * padded + j]))));
      d = _mm512_add_epi64(
          d, _mm512_popcnt_epi64(_mm512_xor_si512(x3, _mm512_loadu_si512(&bt[3 * padded + j]))));
      const __mmask8 lt_best = _mm512_mask_cmplt_epi64_mask(valid, d, best);
      const __mmask8 lt_second = _mm512_mask_cmplt_epi64_mask(valid, d, second);
      second = _mm512_mask_mov_epi64(second, lt_second, d);
      second = _mm512_mask_mov_epi64(second, lt_best, best);
      best = _mm512_mask_mov_epi64(best, lt_best, d);
      arg = _mm512_mask_mov_epi64(arg, lt_best, index);
      const __m512i cb = _mm512_loadu_si512(&col_best[j]);
      const __mmask8 lt_col = _mm512_mask_cmplt_epi64_mask(valid, d, cb);
      _mm512_storeu_si512(&col_best[j], _mm512_mask_mov_epi64(cb, lt_col, d));
      _mm512_mask_storeu_epi64(&col_arg[j], lt_col, row);
      index = _mm512_add_epi64(index, eight);
    }
    alignas(64) std::array<std::int64_t, 8> lb{}, ls{}, la{};
    _mm512_store_si512(lb.data(), best);
    _mm512_store_si512(ls.data(), second);
    _mm512_store_si512(la.data(), arg);
    // The row's best is the lanes' least best, at the lowest index holding it; its second best
    // the second least of the lanes' bests and seconds taken together.
    int b1 = 257, b2 = 257, where = -1;
    for (int l = 0; l < 8; ++l) {
      for (const std::int64_t v : {lb[l], ls[l]}) {
        if (v < b1) {
          b2 = b1;
          b1 = static_cast<int>(v);
        } else if (v < b2) {
          b2 = static_cast<int>(v);
        }
      }
    }
    for (int l = 0; l < 8; ++l) {
      if (lb[l] == b1 && la[l] >= 0 && (where < 0 || la[l] < where)) {
        where = static_cast<int>(la[l]);
      }
    }
    n.row_best[i] = b1;
    n.row_second[i] = b2;
    n.row_arg[i] = where;
  }
  for (std::size_t j = 0; j < nb; ++j) {
    n.col_best[j] = static_cast<int>(col_best[j]);
    n.col_arg[j] = static_cast<int>(col_arg[j]);
  }
}

}  // namespace headway::features::internal
