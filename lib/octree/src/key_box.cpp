#include "key_box.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>

namespace headway::octree::internal {
namespace {

bool HasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

int Steps(const KeyBox::RayStart& r) {
  return std::abs(r.last[0] - r.key[0]) + std::abs(r.last[1] - r.key[1]) +
         std::abs(r.last[2] - r.key[2]);
}

}  // namespace

std::vector<std::size_t> KeyBox::SetRays(const octomap::OcTree& tree,
                                         const octomap::point3d& origin,
                                         const std::vector<octomap::point3d>& ends, bool vector) {
  std::vector<std::size_t> declined;
  const bool eight = vector && HasAvx512();
  // Rays are started and traced a batch at a time, eight of about the same number of steps to a
  // group, so that a group's lanes finish together. 2 048 starts of 104 bytes are 208 kB: they
  // stay in a core's L2 cache beside the 0.6 MB cube. The batch size changes only the speed,
  // never the keys (the union of the rays' keys).
  constexpr std::size_t kBatch = 2048;
  std::vector<RayStart> starts;
  std::vector<std::size_t> ids;
  starts.reserve(std::min(kBatch, ends.size()));
  ids.reserve(starts.capacity());
  std::vector<std::uint32_t> count, order;
  bool origin_set = false;
  for (std::size_t b = 0; b < ends.size(); b += kBatch) {
    starts.clear();
    ids.clear();
    const std::size_t e = std::min(ends.size(), b + kBatch);
    for (std::size_t i = b; i < e; ++i) {
      RayStart r;
      const Begin begin = Start(tree, origin, ends[i], r);
      if (begin == Begin::kEmpty) continue;
      if (begin == Begin::kDecline) {
        declined.push_back(i);
        continue;
      }
      if (!origin_set) {  // every ray's first key: the origin's
        SetIndex(r.index);
        origin_set = true;
      }
      starts.push_back(r);
      ids.push_back(i);
    }
    if (!eight) {
      for (std::size_t j = 0; j < starts.size(); ++j) {
        if (!Trace(starts[j])) declined.push_back(ids[j]);
      }
      continue;
    }
    // Counting sort by steps (at most 3 * side).
    count.assign(3 * static_cast<std::size_t>(side_) + 2, 0);
    for (const RayStart& r : starts) ++count[static_cast<std::size_t>(Steps(r)) + 1];
    for (std::size_t s = 1; s < count.size(); ++s) count[s] += count[s - 1];
    order.resize(starts.size());
    for (std::size_t j = 0; j < starts.size(); ++j) {
      order[count[static_cast<std::size_t>(Steps(starts[j]))]++] = static_cast<std::uint32_t>(j);
    }
    for (std::size_t g = 0; g < order.size(); g += 8) {
      const int n = static_cast<int>(std::min<std::size_t>(8, order.size() - g));
      std::array<const RayStart*, 8> group{};
      std::array<std::size_t, 8> group_ids{};
      for (int j = 0; j < n; ++j) {
        group[j] = &starts[order[g + j]];
        group_ids[j] = ids[order[g + j]];
      }
      TraceEight(group.data(), group_ids.data(), n, declined);
    }
  }
  std::sort(declined.begin(), declined.end());
  return declined;
}

// GCC 12's AVX-512 headers pass _mm512_undefined_* as the masked-off source of unmasked
// intrinsics and warn that it is uninitialised (GCC bug 105593, fixed in GCC 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

// Trace's loop with one ray a lane: the axis masks, additions and comparisons are Trace's, lane
// by lane (IEEE double additions and ordered comparisons; no multiplication to contract), so
// each lane sets the keys Trace would. A lane whose ray has ended idles until the group's last
// has; its bit goes to a scratch word.
__attribute__((target("avx512f"))) void KeyBox::TraceEight(const RayStart* const* starts,
                                                           const std::size_t* ids, int count,
                                                           std::vector<std::size_t>& declined) {
  alignas(64) double t[3][8], d[3][8], len[8];
  alignas(64) std::int64_t k[3][8], last[3][8], step[3][8], jump[3][8], idx[8];
  for (int j = 0; j < 8; ++j) {
    const RayStart& r = *starts[j < count ? j : 0];
    for (int a = 0; a < 3; ++a) {
      t[a][j] = r.t_max[a];
      d[a][j] = r.t_delta[a];
      k[a][j] = r.key[a];
      last[a][j] = r.last[a];
      step[a][j] = r.step[a];
      jump[a][j] = r.step[a] * Stride(a);
    }
    len[j] = r.length;
    idx[j] = r.index;
  }
  __m512d t0 = _mm512_load_pd(t[0]), t1 = _mm512_load_pd(t[1]), t2 = _mm512_load_pd(t[2]);
  const __m512d d0 = _mm512_load_pd(d[0]), d1 = _mm512_load_pd(d[1]), d2 = _mm512_load_pd(d[2]);
  const __m512d length = _mm512_load_pd(len);
  __m512i k0 = _mm512_load_si512(k[0]), k1 = _mm512_load_si512(k[1]), k2 = _mm512_load_si512(k[2]);
  const __m512i l0 = _mm512_load_si512(last[0]), l1 = _mm512_load_si512(last[1]),
                l2 = _mm512_load_si512(last[2]);
  const __m512i s0 = _mm512_load_si512(step[0]), s1 = _mm512_load_si512(step[1]),
                s2 = _mm512_load_si512(step[2]);
  const __m512i j0 = _mm512_load_si512(jump[0]), j1 = _mm512_load_si512(jump[1]),
                j2 = _mm512_load_si512(jump[2]);
  __m512i index = _mm512_load_si512(idx);
  const __m512i lo0 = _mm512_set1_epi64(lo_[0]), lo1 = _mm512_set1_epi64(lo_[1]),
                lo2 = _mm512_set1_epi64(lo_[2]), side = _mm512_set1_epi64(side_);
  std::uint64_t scratch = 0;
  const __m512i base = _mm512_set1_epi64(reinterpret_cast<long long>(bits_.data()));
  const __m512i sink = _mm512_set1_epi64(reinterpret_cast<long long>(&scratch));
  const __m512i one = _mm512_set1_epi64(1), low6 = _mm512_set1_epi64(63);
  __mmask8 active = count >= 8 ? static_cast<__mmask8>(0xFF)
                               : static_cast<__mmask8>((1u << static_cast<unsigned>(count)) - 1);
  alignas(64) std::uint64_t* word[8];
  alignas(64) std::uint64_t bit[8];
  while (active) {
    // The lanes step unmasked (a finished lane's steps are never written), so that the chain
    // from one step's t_max to the next runs through no mask but the axis choice.
    const __mmask8 lt01 = _mm512_cmp_pd_mask(t0, t1, _CMP_LT_OQ);
    const __mmask8 lt02 = _mm512_cmp_pd_mask(t0, t2, _CMP_LT_OQ);
    const __mmask8 lt12 = _mm512_cmp_pd_mask(t1, t2, _CMP_LT_OQ);
    const auto x = static_cast<__mmask8>(lt01 & lt02);
    const auto y = static_cast<__mmask8>(~lt01 & lt12);
    const auto z = static_cast<__mmask8>(~(x | y));
    t0 = _mm512_mask_add_pd(t0, x, t0, d0);
    t1 = _mm512_mask_add_pd(t1, y, t1, d1);
    t2 = _mm512_mask_add_pd(t2, z, t2, d2);
    k0 = _mm512_mask_add_epi64(k0, x, k0, s0);
    k1 = _mm512_mask_add_epi64(k1, y, k1, s1);
    k2 = _mm512_mask_add_epi64(k2, z, k2, s2);
    index = _mm512_add_epi64(index, _mm512_mask_mov_epi64(_mm512_mask_mov_epi64(j2, y, j1), x, j0));
    const __mmask8 reached = _mm512_cmpeq_epi64_mask(k0, l0) & _mm512_cmpeq_epi64_mask(k1, l1) &
                             _mm512_cmpeq_epi64_mask(k2, l2);
    const __m512d least = _mm512_min_pd(_mm512_min_pd(t0, t1), t2);  // a value, no NaN
    const __mmask8 beyond = _mm512_cmp_pd_mask(least, length, _CMP_GT_OQ);
    const auto go = static_cast<__mmask8>(active & ~reached & ~beyond);
    const __mmask8 inside = _mm512_cmplt_epu64_mask(_mm512_sub_epi64(k0, lo0), side) &
                            _mm512_cmplt_epu64_mask(_mm512_sub_epi64(k1, lo1), side) &
                            _mm512_cmplt_epu64_mask(_mm512_sub_epi64(k2, lo2), side);
    for (unsigned out = go & ~inside & 0xFFu; out != 0; out &= out - 1) {
      declined.push_back(ids[__builtin_ctz(out)]);
    }
    active = static_cast<__mmask8>(go & inside);
    const __m512i at = _mm512_add_epi64(base, _mm512_slli_epi64(_mm512_srli_epi64(index, 6), 3));
    _mm512_store_si512(word, _mm512_mask_mov_epi64(sink, active, at));
    _mm512_store_si512(bit, _mm512_sllv_epi64(one, _mm512_and_si512(index, low6)));
    for (int j = 0; j < 8; ++j) *word[j] |= bit[j];
  }
}

#pragma GCC diagnostic pop

}  // namespace headway::octree::internal
