#include "headway/pointcloud/filters.hpp"

#include <algorithm>
#include <boost/sort/spreadsort/integer_sort.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "headway/core/large_page_allocator.hpp"
#include "neighbours.hpp"

namespace headway::pointcloud {
namespace {

bool Finite(const pcl::PointXYZRGB& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// A point's voxel and its index in the cloud, as PCL's cloud_point_index_idx (the same layout,
// so that boost's spreadsort, which is not stable, leaves points of one voxel in PCL's order).
struct VoxelOfPoint {
  unsigned int idx;
  unsigned int point;
  bool operator<(const VoxelOfPoint& o) const { return idx < o.idx; }
};

}  // namespace

// The arithmetic of PCL 1.13's filters/impl/voxel_grid.hpp, step for step in float (this file is
// compiled without contracting a*b+c into one rounding, as PCL's library was built, so that a
// point on a voxel face falls on the same side).
ColorCloud VoxelGrid(const ColorCloud& in, float leaf) {
  ColorCloud out;
  out.header = in.header;
  out.sensor_origin_ = in.sensor_origin_;
  out.sensor_orientation_ = in.sensor_orientation_;
  out.height = 1;
  out.is_dense = true;
  if (in.empty()) return out;
  const float inverse = 1.0f / leaf;
  Eigen::Vector4f lo = Eigen::Vector4f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector4f hi = Eigen::Vector4f::Constant(std::numeric_limits<float>::lowest());
  for (const auto& p : in.points) {
    if (!in.is_dense && !Finite(p)) continue;
    lo = lo.cwiseMin(p.getVector4fMap());
    hi = hi.cwiseMax(p.getVector4fMap());
  }
  if (!(lo[0] <= hi[0])) return out;  // no finite point
  std::int64_t span = 1;
  for (int a = 0; a < 3; ++a) span *= static_cast<std::int64_t>((hi[a] - lo[a]) * inverse) + 1;
  if (span > std::numeric_limits<std::int32_t>::max()) {
    throw std::length_error("VoxelGrid: the cloud spans 2^31 voxels or more");
  }
  int min_b[3], div[3];
  for (int a = 0; a < 3; ++a) {
    min_b[a] = static_cast<int>(std::floor(lo[a] * inverse));
    div[a] = static_cast<int>(std::floor(hi[a] * inverse)) - min_b[a] + 1;
  }
  const int mul[3] = {1, div[0], div[0] * div[1]};
  std::vector<VoxelOfPoint> order;
  order.reserve(in.size());
  for (std::size_t n = 0; n < in.size(); ++n) {
    const auto& p = in.points[n];
    if (!in.is_dense && !Finite(p)) continue;
    const int i = static_cast<int>(std::floor(p.x * inverse) - static_cast<float>(min_b[0]));
    const int j = static_cast<int>(std::floor(p.y * inverse) - static_cast<float>(min_b[1]));
    const int k = static_cast<int>(std::floor(p.z * inverse) - static_cast<float>(min_b[2]));
    order.push_back({static_cast<unsigned int>(i * mul[0] + j * mul[1] + k * mul[2]),
                     static_cast<unsigned int>(n)});
  }
  boost::sort::spreadsort::integer_sort(
      order.begin(), order.end(),
      [](const VoxelOfPoint& v, const unsigned offset) { return v.idx >> offset; });
  for (std::size_t first = 0; first < order.size();) {
    std::size_t last = first + 1;
    while (last < order.size() && order[last].idx == order[first].idx) ++last;
    // pcl::CentroidPoint's accumulators: x y z as an Eigen float vector, colours as floats.
    Eigen::Vector3f xyz = Eigen::Vector3f::Zero();
    float r = 0, g = 0, b = 0, alpha = 0;
    for (std::size_t m = first; m < last; ++m) {
      const auto& p = in.points[order[m].point];
      xyz += p.getVector3fMap();
      r += static_cast<float>(p.r);
      g += static_cast<float>(p.g);
      b += static_cast<float>(p.b);
      alpha += static_cast<float>(p.a);
    }
    const float count = static_cast<float>(last - first);
    pcl::PointXYZRGB q;
    q.getVector3fMap() = xyz / count;
    q.rgba = static_cast<std::uint32_t>(alpha / count) << 24 |
             static_cast<std::uint32_t>(r / count) << 16 |
             static_cast<std::uint32_t>(g / count) << 8 | static_cast<std::uint32_t>(b / count);
    out.push_back(q);
    first = last;
  }
  out.height = 1;
  out.is_dense = true;
  return out;
}

// pcl::StatisticalOutlierRemoval's rule (PCL 1.13, filters/impl/statistical_outlier_removal.hpp):
// a point's distance is the mean distance to its mean_k nearest neighbours among the finite
// points; a point is an outlier when its distance exceeds the mean of all distances plus
// stddev_mul of their standard deviation. PCL searches FLANN's exact k-d tree, one point at a
// time on one thread (5.9 s of a 9 s cloud step on 1.1 M points); the neighbour distances here
// come from a grid of cells on every core (neighbours.hpp), the same floats as FLANN's, and the
// sums below are PCL's in PCL's order, so the same points are kept.
ColorCloud RemoveStatisticalOutliers(ColorCloud in, int mean_k, double stddev_mul) {
  const std::size_t n = in.size();
  if (n == 0) return in;
  // The finite points, in order, as PCL's KdTreeFLANN copies them into its index. The
  // temporaries are hundreds of MB on a roadway's cloud: on huge pages they fault in 2 MB at a
  // time, not 4 kB.
  core::LargeVector<float> xyz(3 * n);
  core::LargeVector<std::size_t> original;
  original.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = in[i];
    if (!Finite(p)) continue;
    float* q = xyz.data() + 3 * original.size();
    q[0] = p.x;
    q[1] = p.y;
    q[2] = p.z;
    original.push_back(i);
  }
  const std::size_t m = original.size();
  core::LargeVector<float> distances(n, 0.0f);
  core::LargeVector<char> valid(n, 0);
  if (m > static_cast<std::size_t>(mean_k)) {  // mean_k neighbours besides the point itself
    const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    core::LargeVector<float> mean(m);
    internal::MeanNeighbourDistances(xyz.data(), m, mean_k, threads, mean.data());
    for (std::size_t q = 0; q < m; ++q) {
      distances[original[q]] = mean[q];
      valid[original[q]] = 1;
    }
  }
  double sum = 0, sq_sum = 0;
  int valid_distances = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += distances[i];
    sq_sum += distances[i] * distances[i];
    valid_distances += valid[i];
  }
  const double mean = sum / static_cast<double>(valid_distances);
  const double variance = (sq_sum - sum * sum / static_cast<double>(valid_distances)) /
                          (static_cast<double>(valid_distances) - 1);
  const double threshold = mean + stddev_mul * std::sqrt(variance);
  // Compacted in place (a new cloud's pages cost more than the copies on a large one).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (distances[i] > threshold) continue;
    in.points[kept++] = in.points[i];
  }
  in.points.resize(kept);
  in.width = static_cast<std::uint32_t>(kept);
  in.height = 1;
  return in;
}

}  // namespace headway::pointcloud
