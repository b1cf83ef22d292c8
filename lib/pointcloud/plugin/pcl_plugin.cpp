// libheadway_pcl.so: the PCL calls behind pointcloud/pcl_ops.hpp, in a plugin loaded on demand.
// Nothing may throw across the plugin boundary: every entry returns a status.

#include <pcl/conversions.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <flann/flann.hpp>
#include <thread>
#include <vector>

#include "plugin_api.hpp"

namespace headway::pointcloud {
namespace {

int SavePcd(const char* file, const ColorCloud& cloud) {
  try {
    return pcl::io::savePCDFileBinaryCompressed(file, cloud) == 0 ? 0 : 1;
  } catch (...) {
    return 1;
  }
}

int SavePly(const char* file, const ColorCloud& cloud) {
  try {
    pcl::PLYWriter writer;
    return writer.write(file, cloud, /*binary=*/true, /*use_camera=*/false) == 0 ? 0 : 1;
  } catch (...) {
    return 1;
  }
}

int ReadPcd(const char* file, ColorCloud& cloud, const char** missing) {
  try {
    // Through PCL's untyped cloud: its typed conversion indexes element 0 of an empty cloud
    // (undefined behaviour UBSan reports), so an empty file stops before it.
    pcl::PCLPointCloud2 blob;
    pcl::PCDReader reader;
    if (reader.read(file, blob) != 0) return 1;
    for (const char* name : {"x", "y", "z"}) {
      if (pcl::getFieldIndex(blob, name) < 0) {
        *missing = name;
        return 2;
      }
    }
    cloud.clear();
    if (static_cast<std::size_t>(blob.width) * blob.height == 0) return 0;
    pcl::fromPCLPointCloud2(blob, cloud);
    return 0;
  } catch (...) {
    return 1;
  }
}

int VoxelGrid(const ColorCloud::ConstPtr& in, float leaf, ColorCloud& out) {
  try {
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(in);
    grid.filter(out);
    return 0;
  } catch (...) {
    return 1;
  }
}

// pcl::StatisticalOutlierRemoval's rule (PCL 1.13, filters/impl/statistical_outlier_removal.hpp)
// with its neighbour searches spread over the cores: the k-d tree pcl::search::KdTree builds
// (FLANN's single index with leaves of 15 over the finite points' x y z, exact unsorted
// searches), searched in blocks of points, one FLANN call a block instead of one a point (each
// call enters an OpenMP region: on a simulated roadway's 1.1 M points that was most of the
// step), and the same sums in the same order, so the same points are kept. A point's distance
// is the mean distance to its mean_k nearest neighbours; a point is an outlier when its
// distance exceeds the mean of all distances plus stddev_mul of their standard deviation.
// PCL's own filter searches on one thread (5.9 s of a 9 s cloud step on 1.1 M points).
int OutlierRemoval(const ColorCloud::ConstPtr& in, int mean_k, double stddev_mul, ColorCloud& out) {
  try {
    const std::size_t n = in->size();
    out.clear();
    out.header = in->header;
    out.sensor_origin_ = in->sensor_origin_;
    out.sensor_orientation_ = in->sensor_orientation_;
    if (n == 0) return 0;
    // The finite points, in order, as PCL's KdTreeFLANN copies them into its index.
    std::vector<float> xyz;
    std::vector<std::size_t> original;
    xyz.reserve(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = (*in)[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      xyz.insert(xyz.end(), {p.x, p.y, p.z});
      original.push_back(i);
    }
    const std::size_t m = original.size();
    const int searcher_k = mean_k + 1;  // the results include the query point
    std::vector<float> distances(n, 0.0f);
    std::vector<char> valid(n, 0);
    if (m >= static_cast<std::size_t>(searcher_k)) {
      ::flann::Index<::flann::L2_Simple<float>> index(::flann::Matrix<float>(xyz.data(), m, 3),
                                                      ::flann::KDTreeSingleIndexParams(15));
      index.buildIndex();
      ::flann::SearchParams params(-1, 0.0f, false);  // as KdTreeFLANN's: exact, unsorted
      params.cores = 1;
      const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
      std::atomic<std::size_t> next{0};
      constexpr std::size_t kBlock = 4096;
      auto work = [&]() {
        std::vector<int> nn_indices(kBlock * static_cast<std::size_t>(searcher_k));
        std::vector<float> nn_dists(kBlock * static_cast<std::size_t>(searcher_k));
        for (std::size_t begin = next.fetch_add(kBlock); begin < m;
             begin = next.fetch_add(kBlock)) {
          const std::size_t count = std::min(m, begin + kBlock) - begin;
          ::flann::Matrix<float> queries(xyz.data() + 3 * begin, count, 3);
          ::flann::Matrix<int> found(nn_indices.data(), count,
                                     static_cast<std::size_t>(searcher_k));
          ::flann::Matrix<float> dists(nn_dists.data(), count,
                                       static_cast<std::size_t>(searcher_k));
          index.knnSearch(queries, found, dists, static_cast<std::size_t>(searcher_k), params);
          for (std::size_t q = 0; q < count; ++q) {
            const float* d = dists[q];
            double dist_sum = 0.0;
            for (int k = 1; k < searcher_k; ++k) dist_sum += std::sqrt(static_cast<double>(d[k]));
            const std::size_t i = original[begin + q];
            distances[i] = static_cast<float>(dist_sum / mean_k);
            valid[i] = 1;
          }
        }
      };
      std::vector<std::thread> pool;
      for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
      work();
      for (auto& t : pool) t.join();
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
    for (std::size_t i = 0; i < n; ++i) {
      if (distances[i] > threshold) continue;
      out.push_back((*in)[i]);
    }
    out.width = static_cast<std::uint32_t>(out.size());
    out.height = 1;
    out.is_dense = in->is_dense;
    return 0;
  } catch (...) {
    return 1;
  }
}

int OutlierRemovalPcl(const ColorCloud::ConstPtr& in, int mean_k, double stddev_mul,
                      ColorCloud& out) {
  try {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZRGB> sor;
    sor.setInputCloud(in);
    sor.setMeanK(mean_k);
    sor.setStddevMulThresh(stddev_mul);
    sor.filter(out);
    return 0;
  } catch (...) {
    return 1;
  }
}

constexpr PluginApi kApi{kPluginAbi, SavePcd,        SavePly,          ReadPcd,
                         VoxelGrid,  OutlierRemoval, OutlierRemovalPcl};

}  // namespace
}  // namespace headway::pointcloud

extern "C" __attribute__((visibility("default"))) const headway::pointcloud::PluginApi*
headway_pcl_plugin_api() {
  return &headway::pointcloud::kApi;
}
