#include "map_truth.hpp"

#include <pcl/kdtree/kdtree_flann.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <unordered_map>

#include "headway/io/config.hpp"
#include "headway/sim/options.hpp"
#include "headway/sim/simulate.hpp"

namespace headway::testing {

namespace {
constexpr double kSampleRangeFactor = 1.25;  // surface samples out to 1.25 x max_range
}  // namespace

sim::Scene ReadMapScene(const std::filesystem::path& sequence) {
  sim::SimOptions options;
  io::ConfigReader reader(sequence / "sim.yaml");
  sim::Fields(reader, options);
  reader.Finish();
  return sim::BuildMapScene(options);
}

MapTruthFigures CheckMapsAgainstScene(const sim::Scene& scene,
                                      const std::vector<octree::MapFrame>& frames,
                                      const core::CameraIntrinsics& k,
                                      const octree::OctreeOptions& options,
                                      const octomap::OcTree& tree, const io::ColorCloud& cloud) {
  const int pixel_step = options.pixel_step;
  // Undistorted unit rays of the sampled pixels.
  std::vector<cv::Point2f> pixels, rays;
  for (int v = 0; v < k.height; v += pixel_step) {
    for (int u = 0; u < k.width; u += pixel_step) pixels.emplace_back(u, v);
  }
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(k.distortion.data()));
  cv::undistortPoints(pixels, rays, K, dist);

  // True surface voxels, and true surface samples (one per 1 cm cell) with normals.
  octomap::KeySet truth;
  auto samples = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<Eigen::Vector3f> normals;
  std::unordered_map<std::int64_t, int> sample_cells;
  // Surface samples reach past max_range: a noisy reading just inside max_range comes from a
  // surface just beyond it (depth noise is 5 cm at 6 m), which must be there to measure it
  // against. The observed voxels stay within max_range, what the map could have seen.
  const float sample_range = static_cast<float>(kSampleRangeFactor * options.max_range);
  for (const auto& f : frames) {
    const Eigen::Matrix3f R = f.T_map_camera.RotationMatrix().cast<float>();
    const Eigen::Vector3f c = f.T_map_camera.translation().cast<float>();
    for (const auto& r : rays) {
      const Eigen::Vector3f d = (R * Eigen::Vector3f(r.x, r.y, 1.0f)).normalized();
      const auto hit = scene.Cast(c, d, sample_range);
      if (!hit) continue;
      const Eigen::Vector3f p = c + hit->distance * d;
      if (hit->distance <= options.max_range) {
        truth.insert(tree.coordToKey(octomap::point3d(p.x(), p.y(), p.z())));
      }
      const Eigen::Vector3i cell = (p / 0.01f).array().floor().cast<int>();
      const std::int64_t id = (static_cast<std::int64_t>(cell.x() & 0x1fffff) << 42) |
                              (static_cast<std::int64_t>(cell.y() & 0x1fffff) << 21) |
                              static_cast<std::int64_t>(cell.z() & 0x1fffff);
      if (sample_cells.emplace(id, 0).second) {
        samples->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
        normals.push_back(scene.Normal(hit->triangle));
      }
    }
  }

  MapTruthFigures out;
  out.observed_surface = truth.size();
  for (const auto& key : truth) {
    const octomap::OcTreeNode* n = tree.search(key);
    if (n && tree.isNodeOccupied(n)) ++out.observed_occupied;
  }
  const int depth = static_cast<int>(tree.getTreeDepth());
  for (auto it = tree.begin_leafs(), e = tree.end_leafs(); it != e; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // A pruned leaf stands for 2^(depth - leaf depth) voxels a side.
    const int side = 1 << (depth - static_cast<int>(it.getDepth()));
    const octomap::OcTreeKey base = it.getIndexKey();
    for (int x = 0; x < side; ++x)
      for (int y = 0; y < side; ++y)
        for (int z = 0; z < side; ++z) {
          const octomap::OcTreeKey key(base[0] + x, base[1] + y, base[2] + z);
          ++out.occupied_voxels;
          bool near = false;
          for (int dx = -1; dx <= 1 && !near; ++dx)
            for (int dy = -1; dy <= 1 && !near; ++dy)
              for (int dz = -1; dz <= 1 && !near; ++dz) {
                near = truth.count(octomap::OcTreeKey(key[0] + dx, key[1] + dy, key[2] + dz)) > 0;
              }
          if (near) ++out.occupied_near_surface;
        }
  }

  if (!samples->empty() && !cloud.empty()) {
    pcl::KdTreeFLANN<pcl::PointXYZ> kd;
    kd.setInputCloud(samples);
    std::vector<int> index(1);
    std::vector<float> d2(1);
    double sum = 0.0, sum_near = 0.0;
    for (const auto& p : cloud.points) {
      const pcl::PointXYZ q(p.x, p.y, p.z);
      if (kd.nearestKSearch(q, 1, index, d2) < 1) continue;
      const Eigen::Vector3f s = samples->points[index[0]].getVector3fMap();
      const Eigen::Vector3f delta = q.getVector3fMap() - s;
      // Point-to-plane near the surface; plain distance farther away.
      const double e = delta.norm() < 0.05 ? std::abs(normals[index[0]].dot(delta)) : delta.norm();
      sum += e * e;
      ++out.cloud_points;
      if (delta.norm() < 0.05) {
        sum_near += e * e;
      } else {
        ++out.cloud_far;
        out.far_points.push_back(q.getVector3fMap());
      }
    }
    out.cloud_rms = std::sqrt(sum / std::max<std::size_t>(1, out.cloud_points));
    out.cloud_rms_near =
        std::sqrt(sum_near / std::max<std::size_t>(1, out.cloud_points - out.cloud_far));
  }
  return out;
}

}  // namespace headway::testing
