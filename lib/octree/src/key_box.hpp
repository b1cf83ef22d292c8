#pragma once
#include <octomap/OcTree.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace headway::octree::internal {

// The voxels a frame's rays traverse, as one bit each in the cube of keys within max_range of
// the sensor (167^3 bits, 0.6 MB, at 5 cm and 4 m): std::unordered_set's node per key made the
// hashing and its allocations half of the octree's time. Keys() lists them z, then y, then x.
class KeyBox {
 public:
  // nullopt when the cube would exceed kMaxBits (a fine resolution with a long range).
  static std::optional<KeyBox> Around(const octomap::OcTreeKey& centre, int radius) {
    const std::uint64_t side = 2 * static_cast<std::uint64_t>(radius) + 1;
    if (side * side * side > kMaxBits) return std::nullopt;
    KeyBox box;
    box.side_ = static_cast<int>(side);
    for (int a = 0; a < 3; ++a) box.lo_[a] = static_cast<int>(centre[a]) - radius;
    box.bits_.assign((side * side * side + 63) / 64, 0);
    return box;
  }
  // False when the key lies outside the cube.
  bool Set(const octomap::OcTreeKey& k, bool value) {
    std::size_t i = 0;
    for (int a = 2; a >= 0; --a) {
      const int d = static_cast<int>(k[a]) - lo_[a];
      if (d < 0 || d >= side_) return false;
      i = i * static_cast<std::size_t>(side_) + static_cast<std::size_t>(d);
    }
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    bits_[i >> 6] = value ? (bits_[i >> 6] | bit) : (bits_[i >> 6] & ~bit);
    return true;
  }
  // Where a ray's traversal starts: computeRayKeys's initial phase, in its arithmetic.
  struct RayStart {
    double t_max[3], t_delta[3];
    double length;  // computeRayKeys compares the double t_max with the float length
    int key[3], last[3], step[3];
    std::ptrdiff_t index;  // the origin's bit
  };
  enum class Begin { kEmpty, kTrace, kDecline };
  // kEmpty: origin and end share a voxel (computeRayKeys lists no key); kDecline: out of the
  // tree's bounds or the origin outside the cube (cast it with computeRayKeys).
  Begin Start(const octomap::OcTree& tree, const octomap::point3d& origin,
              const octomap::point3d& end, RayStart& r) const {
    octomap::OcTreeKey key_origin, key_end;
    if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) {
      return Begin::kDecline;
    }
    if (key_origin == key_end) return Begin::kEmpty;
    r.index = 0;
    for (int a = 0; a < 3; ++a) {
      r.key[a] = static_cast<int>(key_origin[a]);
      r.last[a] = static_cast<int>(key_end[a]);
      const int d = r.key[a] - lo_[a];
      if (d < 0 || d >= side_) return Begin::kDecline;
      r.index += d * Stride(a);
    }
    octomap::point3d direction = end - origin;
    const float length = static_cast<float>(direction.norm());
    r.length = length;
    direction /= length;
    const double resolution = tree.getResolution();
    for (int a = 0; a < 3; ++a) {
      r.step[a] = direction(a) > 0.0 ? 1 : direction(a) < 0.0 ? -1 : 0;
      if (r.step[a] != 0) {
        double border = tree.keyToCoord(key_origin[a]);
        border += static_cast<float>(r.step[a] * resolution * 0.5);
        r.t_max[a] = (border - origin(a)) / direction(a);
        r.t_delta[a] = resolution / std::fabs(direction(a));
      } else {
        r.t_max[a] = std::numeric_limits<double>::max();
        r.t_delta[a] = std::numeric_limits<double>::max();
      }
    }
    return Begin::kTrace;
  }
  // computeRayKeys's incremental phase from `r` (its origin's bit set by the caller), the keys
  // set as bits. False when the ray leaves the cube (the bits set so far are keys of the ray).
  bool Trace(const RayStart& r) {
    // computeRayKeys's steps with its choice of axis (the least t_max, ties to the later axis),
    // the loop's values in locals (through std::min's references and the arrays they stayed in
    // memory: a tenth of the octree stage's time on the simulated sweep, 23.9 -> 21.2 s).
    double t0 = r.t_max[0], t1 = r.t_max[1], t2 = r.t_max[2];
    const double d0 = r.t_delta[0], d1 = r.t_delta[1], d2 = r.t_delta[2];
    const double length = r.length;
    int k0 = r.key[0], k1 = r.key[1], k2 = r.key[2];
    const int lo0 = lo_[0], lo1 = lo_[1], lo2 = lo_[2];
    const auto n = static_cast<unsigned>(side_);
    std::ptrdiff_t index = r.index;
    for (;;) {
      const bool x = t0 < t1 && t0 < t2;
      const bool y = !(t0 < t1) && t1 < t2;
      const bool z = !x && !y;
      t0 += x ? d0 : 0.0;
      t1 += y ? d1 : 0.0;
      t2 += z ? d2 : 0.0;
      k0 += x ? r.step[0] : 0;
      k1 += y ? r.step[1] : 0;
      k2 += z ? r.step[2] : 0;
      index += x ? r.step[0] * Stride(0) : y ? r.step[1] * Stride(1) : r.step[2] * Stride(2);
      if (k0 == r.last[0] && k1 == r.last[1] && k2 == r.last[2]) return true;
      // The least t_max, by value (std::min's references kept them in memory).
      const double t01 = t1 < t0 ? t1 : t0;
      if ((t2 < t01 ? t2 : t01) > length) return true;
      if (static_cast<unsigned>(k0 - lo0) >= n || static_cast<unsigned>(k1 - lo1) >= n ||
          static_cast<unsigned>(k2 - lo2) >= n) {
        return false;
      }
      SetIndex(index);
    }
  }
  // Sets the voxels tree.computeRayKeys(origin, end) lists: Amanatides & Woo's DDA in OctoMap's
  // own arithmetic (the same floats and doubles, so the same keys), with the bit index stepped by
  // one stride a voxel instead of a key list and a bounds check per voxel. False when the ray is
  // out of the tree's bounds or leaves the cube; the caller then casts it with computeRayKeys
  // (the bits set so far are keys of that ray too).
  bool SetRay(const octomap::OcTree& tree, const octomap::point3d& origin,
              const octomap::point3d& end) {
    RayStart r;
    switch (Start(tree, origin, end, r)) {
      case Begin::kEmpty:
        return true;
      case Begin::kDecline:
        return false;
      case Begin::kTrace:
        break;
    }
    SetIndex(r.index);
    return Trace(r);
  }
  // SetRay for every ray from `origin` to `ends`, eight at a time on AVX-512 (one ray a 64-bit
  // lane, the same double additions and comparisons as Trace, so the same keys; rays of about
  // the same number of steps share a group) and one at a time without it or when `vector` is
  // false. Returns the indices into `ends` of the rays SetRay would decline, in order.
  std::vector<std::size_t> SetRays(const octomap::OcTree& tree, const octomap::point3d& origin,
                                   const std::vector<octomap::point3d>& ends, bool vector = true);
  std::vector<octomap::OcTreeKey> Keys() const {
    std::vector<octomap::OcTreeKey> out;
    // The bits in order; a row (side_ bits along x) found by stepping, not by dividing each bit's
    // index (three divisions a key were most of the time a frame's listing took).
    const std::size_t s = static_cast<std::size_t>(side_);
    std::size_t row = 0, row_start = 0;  // row = y + side * z
    int y = lo_[1], z = lo_[2];
    for (std::size_t w = 0; w < bits_.size(); ++w) {
      for (std::uint64_t word = bits_[w]; word != 0; word &= word - 1) {
        const std::size_t i = 64 * w + static_cast<std::size_t>(__builtin_ctzll(word));
        if (i >= row_start + s) {
          row = i / s;
          row_start = row * s;
          y = lo_[1] + static_cast<int>(row % s);
          z = lo_[2] + static_cast<int>(row / s);
        }
        out.emplace_back(static_cast<octomap::key_type>(lo_[0] + static_cast<int>(i - row_start)),
                         static_cast<octomap::key_type>(y), static_cast<octomap::key_type>(z));
      }
    }
    return out;
  }

 private:
  void SetIndex(std::ptrdiff_t i) {
    const auto u = static_cast<std::size_t>(i);
    bits_[u >> 6] |= std::uint64_t{1} << (u & 63);
  }
  std::ptrdiff_t Stride(int axis) const {
    const std::ptrdiff_t side = side_;
    return axis == 0 ? 1 : axis == 1 ? side : side * side;
  }
  // Traces `count` (<= 8) rays of `starts` at once; rays that leave the cube go to `declined`.
  void TraceEight(const RayStart* const* starts, const std::size_t* ids, int count,
                  std::vector<std::size_t>& declined);

  static constexpr std::uint64_t kMaxBits = std::uint64_t{1} << 27;  // 16 MB
  int side_ = 0;
  int lo_[3] = {0, 0, 0};
  std::vector<std::uint64_t> bits_;
};

}  // namespace headway::octree::internal
