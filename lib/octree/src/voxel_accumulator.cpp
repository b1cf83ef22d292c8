#include "voxel_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "headway/core/large_page_allocator.hpp"

namespace headway::octree::internal {

std::size_t VoxelAccumulator::KeyHash::operator()(const Key& key) const {
  // splitmix64's finaliser over the three indices packed in 64 bits (collisions between far
  // voxels only cost a probe).
  const std::uint64_t h = static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.i)) ^
                          (static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.j)) << 21) ^
                          (static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.k)) << 42);
  return static_cast<std::size_t>(core::Mix64(h));
}

VoxelAccumulator::VoxelAccumulator(double leaf)
    // As pcl::VoxelGrid::setLeafSize(float) and its inverse_leaf_size_.
    : inverse_leaf_(1.0f / static_cast<float>(leaf)) {}

void VoxelAccumulator::Add(const pointcloud::ColorCloud& cloud) {
  // A frame's points are distinct voxels scattered over a table larger than the caches; visited
  // in the order of their home slots, the lookups walk it forwards. Points of one voxel share a
  // home slot and keep their order (the sort key ends in the point's index), so a voxel's sums
  // still grow in the order its points arrive.
  if (cloud.size() >> 32) throw std::length_error("VoxelAccumulator: a cloud of 2^32 points");
  std::vector<std::pair<std::uint64_t, Key>> order;
  order.reserve(cloud.size());
  for (std::size_t n = 0; n < cloud.size(); ++n) {
    const auto& p = cloud.points[n];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    order.push_back({n, Key{static_cast<std::int32_t>(std::floor(p.x * inverse_leaf_)),
                            static_cast<std::int32_t>(std::floor(p.y * inverse_leaf_)),
                            static_cast<std::int32_t>(std::floor(p.z * inverse_leaf_))}});
  }
  sums_.Reserve(sums_.size() + order.size());
  for (auto& [rank, key] : order) rank |= static_cast<std::uint64_t>(sums_.Home(key)) << 32;
  // By rank: stably by home slot (the lower half, the point's index, already ascends), as a
  // radix sort of the slot's bits in two counting passes (std::sort took a tenth of the octree's
  // CPU on the simulated hand-held sweep).
  int bits = 0;
  while ((std::size_t{1} << bits) < sums_.capacity()) ++bits;
  const int low = (bits + 1) / 2;
  std::vector<std::pair<std::uint64_t, Key>> sorted(order.size());
  auto pass = [&](const std::vector<std::pair<std::uint64_t, Key>>& from,
                  std::vector<std::pair<std::uint64_t, Key>>& to, int shift, int width) {
    const std::uint64_t digit_mask = (std::uint64_t{1} << width) - 1;
    std::vector<std::size_t> start((std::size_t{1} << width) + 1, 0);
    for (const auto& e : from) ++start[((e.first >> 32 >> shift) & digit_mask) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (const auto& e : from) to[start[(e.first >> 32 >> shift) & digit_mask]++] = e;
  };
  pass(order, sorted, 0, low);
  pass(sorted, order, low, std::max(bits - low, 0));
  // The slots a few points ahead are fetched while this one is summed: a frame's voxels lie
  // about 50 slots (2 kB) apart in a table larger than the caches. 16 points of about 6 ns of
  // summing each cover a memory access (about 100 ns); the distance changes only the speed.
  constexpr std::size_t kAhead = 16;
  for (std::size_t m = 0; m < order.size(); ++m) {
    if (m + kAhead < order.size()) sums_.Prefetch(order[m + kAhead].first >> 32);
    const auto& [rank, key] = order[m];
    const auto& p = cloud.points[rank & 0xffffffffu];
    Sum& s = sums_[key];
    s.x += p.x;
    s.y += p.y;
    s.z += p.z;
    s.r += static_cast<float>(p.r);
    s.g += static_cast<float>(p.g);
    s.b += static_cast<float>(p.b);
    s.a += static_cast<float>(p.a);
    ++s.n;
    ++points_;
  }
}

pointcloud::ColorCloud VoxelAccumulator::Centroids() const {
  // PCL's order (z index, then y, then x). Indices within +-2^20 (21 km at 2 cm) sort as one
  // integer, biased and packed z-y-x, which orders them alike and sorts twice as fast (9 M voxels
  // of the simulated roadway); beyond that, as a tuple.
  constexpr std::int64_t kBias = std::int64_t{1} << 20;
  bool packable = true;
  std::vector<std::pair<std::uint64_t, const Sum*>> packed;
  packed.reserve(sums_.size());
  sums_.ForEach([&](const Key& key, const Sum& sum) {
    for (const std::int32_t v : {key.i, key.j, key.k}) packable &= v >= -kBias && v < kBias;
    packed.emplace_back(static_cast<std::uint64_t>(key.k + kBias) << 42 |
                            static_cast<std::uint64_t>(key.j + kBias) << 21 |
                            static_cast<std::uint64_t>(key.i + kBias),
                        &sum);
  });
  std::vector<std::pair<Key, const Sum*>> voxels;
  if (packable) {
    std::sort(packed.begin(), packed.end(),
              [](const auto& u, const auto& v) { return u.first < v.first; });
  } else {
    packed.clear();
    voxels.reserve(sums_.size());
    sums_.ForEach([&](const Key& key, const Sum& sum) { voxels.emplace_back(key, &sum); });
    std::sort(voxels.begin(), voxels.end(), [](const auto& u, const auto& v) {
      return std::tie(u.first.k, u.first.j, u.first.i) < std::tie(v.first.k, v.first.j, v.first.i);
    });
  }
  const std::size_t count = sums_.size();
  pointcloud::ColorCloud out;
  out.points.reserve(count);  // a roadway's: 300 MB, faulted in as huge pages where it can be
  core::AdviseHugePages(out.points.data(), count * sizeof(pcl::PointXYZRGB));
  out.resize(count);
  for (std::size_t m = 0; m < count; ++m) {
    const Sum& s = packable ? *packed[m].second : *voxels[m].second;
    const float n = static_cast<float>(s.n);
    pcl::PointXYZRGB& q = out[m];
    q.x = s.x / n;
    q.y = s.y / n;
    q.z = s.z / n;
    q.rgba = static_cast<std::uint32_t>(s.a / n) << 24 | static_cast<std::uint32_t>(s.r / n) << 16 |
             static_cast<std::uint32_t>(s.g / n) << 8 | static_cast<std::uint32_t>(s.b / n);
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
  return out;
}

}  // namespace headway::octree::internal
