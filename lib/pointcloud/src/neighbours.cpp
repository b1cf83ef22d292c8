#include "neighbours.hpp"

#include <algorithm>
#include <array>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <boost/sort/spreadsort/integer_sort.hpp>
#include <cmath>
#include <cstdint>
#include <flann/flann.hpp>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "headway/core/flat_map.hpp"
#include "headway/core/large_page_allocator.hpp"
#include "headway/core/parallel.hpp"

namespace headway::pointcloud::internal {
namespace {

// FLANN's L2_Simple on two 3D float points (its accumulator starts at 0, and 0 + dx * dx is
// dx * dx). This file is compiled without contracting a*b+c, as FLANN's code in filters.cpp is.
inline float SquaredDistance(float ax, float ay, float az, float bx, float by, float bz) {
  const float dx = ax - bx, dy = ay - by, dz = az - bz;
  float r = dx * dx;
  r += dy * dy;
  r += dz * dz;
  return r;
}

// The `count` smallest squared distances seen, ascending (the values FLANN's KNNSimpleResultSet
// keeps); the slots not yet filled hold infinity.
class Smallest {
 public:
  explicit Smallest(int count)
      : count_(static_cast<std::size_t>(count)),
        best_((count_ + 3) / 4 * 4, std::numeric_limits<float>::infinity()) {}
  void Clear() { std::fill(best_.begin(), best_.end(), std::numeric_limits<float>::infinity()); }
  // Infinite until `count` distances were seen.
  float Worst() const { return best_[count_ - 1]; }
  bool Full() const { return !std::isinf(Worst()); }
  // Keeps d if it is among the smallest, without branches: each slot takes the smaller of itself
  // and the larger of its predecessor and d, so that d lands in place and the larger ones move up
  // (a d not below the worst changes nothing: slots equal to d keep their value). Returns the new
  // worst.
  float Insert(float d) {
    float* b = best_.data();
#ifdef __SSE2__
    // Four slots a register; the slots past `count` (padding) take whatever moves up and are
    // never read.
    const __m128 vd = _mm_set1_ps(d);
    __m128 carry = _mm_set1_ps(-std::numeric_limits<float>::infinity());
    for (std::size_t j = 0; j < best_.size(); j += 4) {
      const __m128 cur = _mm_loadu_ps(b + j);
      const __m128 up = _mm_or_ps(_mm_castsi128_ps(_mm_slli_si128(_mm_castps_si128(cur), 4)),
                                  _mm_castsi128_ps(_mm_srli_si128(_mm_castps_si128(carry), 12)));
      _mm_storeu_ps(b + j, _mm_min_ps(cur, _mm_max_ps(up, vd)));
      carry = cur;
    }
#else
    for (std::size_t j = best_.size() - 1; j > 0; --j) b[j] = std::min(b[j], std::max(b[j - 1], d));
    b[0] = std::min(b[0], d);
#endif
    return b[count_ - 1];
  }
  // The mean of the square roots of all but the smallest, summed in ascending order.
  float MeanOfRest() const {
    double sum = 0.0;
    for (std::size_t k = 1; k < count_; ++k) sum += std::sqrt(static_cast<double>(best_[k]));
    return static_cast<float>(sum / static_cast<double>(count_ - 1));
  }

 private:
  std::size_t count_;
  std::vector<float> best_;  // count_ slots, padded to whole registers
};

// The points sorted into cubic cells of side `cell` over their bounding box; occupied cells by
// key (z, then y, then x index), each cell's points contiguous.
struct Grid {
  double lo[3] = {0, 0, 0};
  double cell = 1.0;
  std::int64_t n[3] = {1, 1, 1};
  // Hundreds of MB on a roadway: on huge pages.
  core::LargeVector<std::uint64_t> keys;   // occupied cells, ascending
  core::LargeVector<std::uint32_t> first;  // cell c's points are [first[c], first[c + 1])
  core::LargeVector<float> x, y, z;        // the points in cell order
  core::LargeVector<std::uint32_t> original;

  std::int64_t Coordinate(float v, int a) const {
    const double t = std::floor((static_cast<double>(v) - lo[a]) / cell);
    if (!(t > 0.0)) return 0;
    return std::min<std::int64_t>(static_cast<std::int64_t>(std::min(t, 9e15)), n[a] - 1);
  }
  std::uint64_t Key(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::uint64_t>((k * n[1] + j) * n[0] + i);
  }
};

// The cell side at which the cells around a point (3^d of them, d the number of the box's sides
// longer than a cell: a volume, a plane, a line) hold, on average over the box, twice the
// `count` points a search needs, so that nearly every search ends within them. Only the speed
// depends on it (on the simulated sweep's cloud, 1.4 M points, 99.8 % of the searches end there).
double CellSide(const double extent[3], std::size_t m, int count) {
  double sides[3] = {extent[0], extent[1], extent[2]};
  std::sort(sides, sides + 3, std::greater<double>());
  if (!(sides[0] > 0.0)) return 1.0;  // every point in one place: one cell
  for (int d = 3; d >= 1; --d) {
    double measure = 1.0;
    for (int a = 0; a < d; ++a) measure *= sides[a];
    const double per_cell = 2.0 * count / std::pow(3.0, d);
    const double side = std::pow(measure * per_cell / static_cast<double>(m), 1.0 / d);
    if (sides[d - 1] > side) return std::max(side, sides[0] * 1e-6);
  }
  return sides[0];  // the whole cloud within a cell's side
}

// The points' bounding box, metres.
struct Box {
  double lo[3], hi[3];
};

Box BoundingBox(const float* xyz, std::size_t m) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::numeric_limits<double>::infinity();
    b.hi[a] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t i = 0; i < m; ++i) {
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], static_cast<double>(xyz[3 * i + a]));
      b.hi[a] = std::max(b.hi[a], static_cast<double>(xyz[3 * i + a]));
    }
  }
  return b;
}

Grid BuildGrid(const float* xyz, std::size_t m, const Box& box, double cell) {
  Grid g;
  const double* hi = box.hi;
  for (int a = 0; a < 3; ++a) g.lo[a] = box.lo[a];
  // Cells per axis, their product within 2^62 (a coarser grid only costs speed).
  for (;; cell *= 2.0) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) cells *= std::floor((hi[a] - g.lo[a]) / cell) + 1.0;
    if (cells < 4e18) break;
  }
  g.cell = cell;
  for (int a = 0; a < 3; ++a) {
    g.n[a] = static_cast<std::int64_t>(std::floor((hi[a] - g.lo[a]) / cell)) + 1;
  }
  struct Entry {
    std::uint64_t key;
    std::uint32_t point;
  };
  core::LargeVector<Entry> entries(m);
  for (std::size_t i = 0; i < m; ++i) {
    entries[i] = {g.Key(g.Coordinate(xyz[3 * i], 0), g.Coordinate(xyz[3 * i + 1], 1),
                        g.Coordinate(xyz[3 * i + 2], 2)),
                  static_cast<std::uint32_t>(i)};
  }
  boost::sort::spreadsort::integer_sort(
      entries.begin(), entries.end(),
      [](const Entry& e, unsigned offset) { return e.key >> offset; },
      [](const Entry& a, const Entry& b) { return a.key < b.key; });
  g.x.resize(m);
  g.y.resize(m);
  g.z.resize(m);
  g.original.resize(m);
  for (std::size_t s = 0; s < m; ++s) {
    const std::uint32_t i = entries[s].point;
    if (s == 0 || entries[s].key != entries[s - 1].key) {
      g.keys.push_back(entries[s].key);
      g.first.push_back(static_cast<std::uint32_t>(s));
    }
    g.x[s] = xyz[3 * i];
    g.y[s] = xyz[3 * i + 1];
    g.z[s] = xyz[3 * i + 2];
    g.original[s] = i;
  }
  g.first.push_back(static_cast<std::uint32_t>(m));
  return g;
}

// The cell offsets within `ring` (Chebyshev) of a cell, nearest first (by the squared offset),
// so that the worst distance kept falls early and farther cells are skipped whole.
std::vector<std::array<int, 3>> OffsetsNearestFirst(int ring) {
  std::vector<std::array<int, 3>> offsets;
  for (int k = -ring; k <= ring; ++k) {
    for (int j = -ring; j <= ring; ++j) {
      for (int i = -ring; i <= ring; ++i) offsets.push_back({i, j, k});
    }
  }
  std::stable_sort(offsets.begin(), offsets.end(), [](const auto& a, const auto& b) {
    return a[0] * a[0] + a[1] * a[1] + a[2] * a[2] < b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  });
  return offsets;
}

// Searches within `ring` cells (Chebyshev) of a query's cell: the cells' points gathered once
// for every query of the cell, nearest cells first, a cell skipped when its box lies beyond the
// worst distance kept.
class CellSearch {
 public:
  CellSearch(const Grid& g,
             const core::FlatMap<std::uint64_t, std::uint32_t, core::Mix64Hash>& cells, int count,
             int ring)
      : g_(g), cells_(cells), smallest_(count), ring_(ring), offsets_(OffsetsNearestFirst(ring)) {}

  // Gathers the points of the cells within the ring of cell (i, j, k).
  void Gather(const std::int64_t cell[3]) {
    for (int a = 0; a < 3; ++a) cell_[a] = cell[a];
    bx_.clear();
    by_.clear();
    bz_.clear();
    segments_.clear();
    for (const auto& o : offsets_) {
      const std::int64_t i = cell[0] + o[0], j = cell[1] + o[1], k = cell[2] + o[2];
      if (i < 0 || j < 0 || k < 0 || i >= g_.n[0] || j >= g_.n[1] || k >= g_.n[2]) continue;
      const std::uint32_t* c = cells_.Find(g_.Key(i, j, k));
      if (c == nullptr) continue;
      const std::uint32_t b = g_.first[*c], e = g_.first[*c + 1];
      segments_.push_back({static_cast<std::uint32_t>(bx_.size()),
                           static_cast<std::uint32_t>(bx_.size() + (e - b)), o});
      bx_.insert(bx_.end(), g_.x.begin() + b, g_.x.begin() + e);
      by_.insert(by_.end(), g_.y.begin() + b, g_.y.begin() + e);
      bz_.insert(bz_.end(), g_.z.begin() + b, g_.z.begin() + e);
    }
  }

  // Scans the gathered cells for the query at `s` (a sorted point of the gathered cell); true
  // when no point outside them can be nearer than the worst distance kept.
  bool Scan(std::size_t s) {
    const float qx = g_.x[s], qy = g_.y[s], qz = g_.z[s];
    const double q[3] = {qx, qy, qz};
    // The margin covers the rounding of the cells' bounds (double; a point's cell is found to
    // within 1e-16 of its bounds) and of the squared distances (float, a few units of 2^-24
    // relative: the comparisons below keep 1e-6).
    const double margin = 1e-9 * (std::abs(q[0]) + std::abs(q[1]) + std::abs(q[2]) + g_.cell);
    double below[3],
        above[3];  // from the query to its cell's lower and upper faces, less the margin
    for (int a = 0; a < 3; ++a) {
      const double face = g_.lo[a] + static_cast<double>(cell_[a]) * g_.cell;
      below[a] = std::max(0.0, q[a] - face - margin);
      above[a] = std::max(0.0, face + g_.cell - q[a] - margin);
    }
    smallest_.Clear();
    float worst = smallest_.Worst();
    for (const Segment& seg : segments_) {
      if (!std::isinf(worst)) {
        double box = 0.0;
        for (int a = 0; a < 3; ++a) {
          const int o = seg.offset[a];
          if (o == 0) continue;
          const double gap =
              (o < 0 ? below[a] : above[a]) + static_cast<double>(std::abs(o) - 1) * g_.cell;
          box += gap * gap;
        }
        if (box * (1.0 - 1e-6) >= static_cast<double>(worst)) continue;
      }
      std::uint32_t p = seg.begin;
#ifdef __SSE2__
      // Four points at a time, the same float operations lane by lane; only the ones below the
      // worst (as it was at the start of the four) are inserted.
      const __m128 vx = _mm_set1_ps(qx), vy = _mm_set1_ps(qy), vz = _mm_set1_ps(qz);
      for (; p + 4 <= seg.end; p += 4) {
        const __m128 dx = _mm_sub_ps(vx, _mm_loadu_ps(&bx_[p]));
        const __m128 dy = _mm_sub_ps(vy, _mm_loadu_ps(&by_[p]));
        const __m128 dz = _mm_sub_ps(vz, _mm_loadu_ps(&bz_[p]));
        const __m128 d =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
        int below = _mm_movemask_ps(_mm_cmplt_ps(d, _mm_set1_ps(worst)));
        if (below == 0) continue;
        alignas(16) float lanes[4];
        _mm_store_ps(lanes, d);
        for (; below != 0; below &= below - 1) {
          worst = smallest_.Insert(lanes[__builtin_ctz(static_cast<unsigned>(below))]);
        }
      }
#endif
      for (; p < seg.end; ++p) {
        const float d = SquaredDistance(qx, qy, qz, bx_[p], by_[p], bz_[p]);
        if (d < worst) {
          worst = smallest_.Insert(d);
        }
      }
    }
    if (std::isinf(worst)) return false;
    // The nearest any point outside the ring's cells can be: the distance to the ring's faces
    // where cells lie beyond them.
    double bound = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (cell_[a] - ring_ > 0) {
        bound = std::min(bound, below[a] + static_cast<double>(ring_) * g_.cell);
      }
      if (cell_[a] + ring_ < g_.n[a] - 1) {
        bound = std::min(bound, above[a] + static_cast<double>(ring_) * g_.cell);
      }
    }
    return std::isinf(bound) || static_cast<double>(worst) * (1.0 + 1e-6) < bound * bound;
  }

  float MeanOfRest() const { return smallest_.MeanOfRest(); }
  std::size_t gathered() const { return bx_.size(); }  // points in the cells gathered

 private:
  struct Segment {
    std::uint32_t begin, end;
    std::array<int, 3> offset;
  };
  const Grid& g_;
  const core::FlatMap<std::uint64_t, std::uint32_t, core::Mix64Hash>& cells_;
  Smallest smallest_;
  int ring_;
  std::vector<std::array<int, 3>> offsets_;
  std::int64_t cell_[3] = {0, 0, 0};
  std::vector<float> bx_, by_, bz_;
  std::vector<Segment> segments_;
};

}  // namespace

void MeanNeighbourDistances(const float* xyz, std::size_t m, int mean_k, unsigned threads,
                            float* result) {
  const int count = mean_k + 1;  // the query itself among them
  std::fill(result, result + m, 0.0f);
  if (mean_k < 1 || m < static_cast<std::size_t>(count)) return;
  if (m > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("MeanNeighbourDistances: a cloud of 2^32 points or more");
  }

  const Box box = BoundingBox(xyz, m);
  double extent[3];
  for (int a = 0; a < 3; ++a) extent[a] = box.hi[a] - box.lo[a];
  // The side from the box assumes the points fill it; where most of the box is empty (clusters
  // far apart, a wild trajectory's cloud) the occupied cells hold far more points than that.
  // Such a grid is built again with the side shrunk as a surface's density asks (points a cell
  // go with the side squared), at most three times.
  double side = CellSide(extent, m, count);
  Grid grid = BuildGrid(xyz, m, box, side);
  for (int refine = 0; refine < 3; ++refine) {
    const double per_cell = static_cast<double>(m) / static_cast<double>(grid.keys.size());
    if (per_cell <= 4.0 * count) break;
    side *= std::sqrt(2.0 * count / per_cell);
    grid = BuildGrid(xyz, m, box, side);
  }

  // Queries the grid cannot settle within kMaxRing rings (points far from the rest) go to
  // FLANN's exact k-d tree, built on first need; so do those of a cell whose 27 cells hold more
  // than kMaxBlock points (many points in one place: a tree search reaches their neighbours in
  // fewer distances than a scan of the block).
  constexpr int kMaxRing = 3;
  const std::size_t kMaxBlock = 64 * static_cast<std::size_t>(count);
  std::once_flag tree_once;
  std::unique_ptr<::flann::Index<::flann::L2_Simple<float>>> tree;
  auto flann_search = [&](std::size_t i) {
    std::call_once(tree_once, [&] {
      tree = std::make_unique<::flann::Index<::flann::L2_Simple<float>>>(
          ::flann::Matrix<float>(const_cast<float*>(xyz), m, 3),
          ::flann::KDTreeSingleIndexParams(15));
      tree->buildIndex();
    });
    std::vector<int> indices(static_cast<std::size_t>(count));
    std::vector<float> dists(static_cast<std::size_t>(count));
    ::flann::Matrix<float> query(const_cast<float*>(xyz) + 3 * i, 1, 3);
    ::flann::Matrix<int> found(indices.data(), 1, indices.size());
    ::flann::Matrix<float> found_dists(dists.data(), 1, dists.size());
    ::flann::SearchParams params(-1, 0.0f, false);
    params.cores = 1;
    tree->knnSearch(query, found, found_dists, static_cast<std::size_t>(count), params);
    double sum = 0.0;
    for (int k = 1; k < count; ++k) sum += std::sqrt(static_cast<double>(dists[k]));
    return static_cast<float>(sum / mean_k);
  };

  const std::size_t cells = grid.keys.size();
  core::FlatMap<std::uint64_t, std::uint32_t, core::Mix64Hash> cell_of(cells);
  for (std::size_t c = 0; c < cells; ++c) cell_of[grid.keys[c]] = static_cast<std::uint32_t>(c);
  // Cells a thread's turn: enough that its searchers' set-up is nothing beside the searches.
  constexpr std::size_t kCellsATurn = 256;
  // One cell's points: searched in its 27 cells, then 125, then 343, then the tree.
  auto search_cell = [&](std::size_t c, std::vector<CellSearch>& rings) {
    const std::uint64_t key = grid.keys[c];
    const auto n0 = static_cast<std::uint64_t>(grid.n[0]);
    const auto n1 = static_cast<std::uint64_t>(grid.n[1]);
    const std::int64_t cell[3] = {static_cast<std::int64_t>(key % n0),
                                  static_cast<std::int64_t>(key / n0 % n1),
                                  static_cast<std::int64_t>(key / (n0 * n1))};
    rings[0].Gather(cell);
    std::size_t gathered = 1;  // rings gathered for this cell
    const bool dense = rings[0].gathered() > kMaxBlock;
    for (std::uint32_t s = grid.first[c]; s < grid.first[c + 1]; ++s) {
      bool settled = false;
      for (std::size_t r = 0; r < rings.size() && !settled && !dense; ++r) {
        if (r >= gathered) {
          rings[r].Gather(cell);
          gathered = r + 1;
        }
        if (rings[r].Scan(s)) {
          result[grid.original[s]] = rings[r].MeanOfRest();
          settled = true;
        }
      }
      if (!settled) result[grid.original[s]] = flann_search(grid.original[s]);
    }
  };
  core::ParallelFor((cells + kCellsATurn - 1) / kCellsATurn, std::max(1u, threads), 1,
                    [&](std::size_t turn) {
                      std::vector<CellSearch> rings;
                      for (int ring = 1; ring <= kMaxRing; ++ring) {
                        rings.emplace_back(grid, cell_of, count, ring);
                      }
                      const std::size_t end = std::min(cells, (turn + 1) * kCellsATurn);
                      for (std::size_t c = turn * kCellsATurn; c < end; ++c) search_cell(c, rings);
                    });
}

}  // namespace headway::pointcloud::internal
