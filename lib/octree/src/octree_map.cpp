#include "headway/octree/octree_map.hpp"

#include <pcl/common/common.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

#include "headway/core/error.hpp"
#include "headway/core/options.hpp"
#include "headway/pointcloud/filters.hpp"
#include "key_box.hpp"
#include "log_odds_map.hpp"
#include "voxel_accumulator.hpp"

namespace headway::octree {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Normalised undistorted ray (x, y, 1) of every sampled pixel, row-major over the sample grid.
struct RayTable {
  int step = 1, cols = 0, rows = 0;
  int ray_every = 1;  // of the sampled pixels, every n-th along u and v starts an octree ray
  std::vector<cv::Point2f> rays;
};

RayTable MakeRayTable(const core::CameraIntrinsics& k, int step) {
  RayTable t;
  t.step = step;
  t.cols = (k.width + step - 1) / step;
  t.rows = (k.height + step - 1) / step;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(t.cols) * t.rows);
  for (int r = 0; r < t.rows; ++r) {
    for (int c = 0; c < t.cols; ++c) pixels.emplace_back(c * step, r * step);
  }
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(k.distortion.data()));
  cv::undistortPoints(pixels, t.rays, K, dist);
  return t;
}

// One frame back-projected into the map frame.
struct FramePoints {
  octomap::point3d origin;
  octomap::Pointcloud scan;      // every valid reading (the octree truncates beyond max range)
  pointcloud::ColorCloud cloud;  // readings within range, voxel-filtered per frame
  std::size_t raw = 0;
  // With discretize: the frame's octree update, computed in the worker thread as OctoMap's
  // insertPointCloud does (one ray per occupied voxel, free = traversed minus occupied).
  std::vector<octomap::OcTreeKey> free_keys;
  std::vector<octomap::OcTreeKey> occupied_keys;  // distinct
  std::size_t endpoints = 0;                      // distinct voxels of the readings
};

// Voxel-grid filter that never overflows PCL's 32-bit voxel index: a cloud too large for one
// grid is split into slabs on voxel boundaries, so the result equals one big grid's.
void VoxelFilter(const pointcloud::ColorCloud& in, double leaf, pointcloud::ColorCloud& out) {
  out.clear();
  if (in.empty()) return;
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(in, lo, hi);
  const Eigen::Array3d cells = ((hi - lo).head<3>().cast<double>().array() / leaf).floor() + 1.0;
  if (cells.prod() < 1.0e9) {
    out = pointcloud::VoxelGrid(in, static_cast<float>(leaf));
    return;
  }
  int axis = 0;
  cells.maxCoeff(&axis);
  const double split = std::floor(0.5 * (lo[axis] + hi[axis]) / leaf) * leaf;
  pointcloud::ColorCloud low, high;
  for (const auto& p : in.points) (p.getVector3fMap()[axis] < split ? low : high).push_back(p);
  pointcloud::ColorCloud a, b;
  VoxelFilter(low, leaf, a);
  VoxelFilter(high, leaf, b);
  out = a;
  out += b;
}

// OctoMap's computeDiscreteUpdate + computeUpdate, on a const tree (only key arithmetic), so
// frames can be prepared in parallel and applied in order.
void ComputeUpdate(const octomap::OcTree& tree, const OctreeOptions& o, FramePoints& f) {
  // Every ray ends within max_range (plus a voxel of rounding) of the sensor.
  const int radius = static_cast<int>(std::ceil(o.max_range / tree.getResolution())) + 2;
  const octomap::OcTreeKey centre = tree.coordToKey(f.origin);
  std::optional<internal::KeyBox> box = internal::KeyBox::Around(centre, radius);
  // The readings' distinct voxels: a bit each within the cube, a set for the farther ones (the
  // order they come in changes no voxel's update: one ray each, its keys a union).
  std::vector<octomap::OcTreeKey> endpoints;
  {
    std::optional<internal::KeyBox> seen = internal::KeyBox::Around(centre, radius);
    // Readings beyond the cube (along a tunnel, a good share of them): their distinct keys by
    // sorting, packed in 48 bits, where OctoMap's KeySet allocated a node a key.
    std::vector<std::uint64_t> far;
    for (const auto& p : f.scan) {
      const octomap::OcTreeKey key = tree.coordToKey(p);
      if (!seen || !seen->Set(key, true)) {
        far.push_back(static_cast<std::uint64_t>(key[0]) |
                      static_cast<std::uint64_t>(key[1]) << 16 |
                      static_cast<std::uint64_t>(key[2]) << 32);
      }
    }
    if (seen) endpoints = seen->Keys();
    std::sort(far.begin(), far.end());
    far.erase(std::unique(far.begin(), far.end()), far.end());
    for (const std::uint64_t k : far) {
      endpoints.emplace_back(static_cast<octomap::key_type>(k & 0xffff),
                             static_cast<octomap::key_type>((k >> 16) & 0xffff),
                             static_cast<octomap::key_type>(k >> 32));
    }
  }
  f.endpoints = endpoints.size();
  octomap::KeySet free;  // without a box, or for a key outside it
  auto mark_free = [&](const octomap::KeyRay& ray) {
    for (const auto& k : ray) {
      if (!box || !box->Set(k, true)) free.insert(k);
    }
  };
  // One ray to each distinct voxel, clipped at max_range; traced into the cube eight at a time
  // (KeyBox::SetRays), the few it declines (out of the tree or the cube) by computeRayKeys.
  std::vector<octomap::point3d> ends;
  ends.reserve(endpoints.size());
  for (const octomap::OcTreeKey& key : endpoints) {
    const octomap::point3d p = tree.keyToCoord(key);
    const octomap::point3d d = p - f.origin;
    const double range = d.norm();
    if (range <= o.max_range) {
      ends.push_back(p);
      f.occupied_keys.push_back(key);
    } else {
      ends.push_back(f.origin + d * static_cast<float>(o.max_range / range));
    }
  }
  octomap::KeyRay ray;
  auto cast = [&](const octomap::point3d& end) {
    if (tree.computeRayKeys(f.origin, end, ray)) mark_free(ray);
  };
  if (box) {
    for (const std::size_t i : box->SetRays(tree, f.origin, ends)) cast(ends[i]);
  } else {
    for (const auto& end : ends) cast(end);
  }
  for (const auto& key : f.occupied_keys) {
    if (!box || !box->Set(key, false)) free.erase(key);
  }
  if (box) f.free_keys = box->Keys();
  f.free_keys.insert(f.free_keys.end(), free.begin(), free.end());
}

FramePoints LoadFrame(const core::RgbdFrames& source, const MapFrame& f,
                      const core::CameraIntrinsics& k, const RayTable& rays,
                      const octomap::OcTree& tree, const OctreeOptions& o) {
  const core::DepthImage depth_image = source.Depth(f.index);
  const core::ColorImage rgb_image = source.Color(f.index);
  // Headers on the images' data.
  const cv::Mat depth(depth_image.height, depth_image.width, CV_16UC1,
                      const_cast<std::uint16_t*>(depth_image.data.data()));
  const cv::Mat rgb(rgb_image.height, rgb_image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(rgb_image.data.data()));
  if (depth.cols != k.width || depth.rows != k.height) {
    throw core::DataError(source.DepthName(f.index), "",
                          "is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                              ", the camera " + std::to_string(k.width) + "x" +
                              std::to_string(k.height));
  }
  if (rgb.size() != depth.size()) {
    throw core::DataError(source.ColorName(f.index), "", "size differs from its depth");
  }

  const core::Pose3& T = f.T_map_camera;
  const Eigen::Vector3d c = T.translation();
  FramePoints out;
  out.origin = octomap::point3d(c.x(), c.y(), c.z());
  pointcloud::ColorCloud cloud;
  const std::size_t samples = static_cast<std::size_t>(rays.rows) * rays.cols;
  cloud.reserve(samples);
  out.scan.reserve(samples);
  const double scale = 1.0 / k.depth_scale;
  const double cloud_range = o.cloud_max_range > 0.0 ? o.cloud_max_range : o.max_range;
  for (int r = 0; r < rays.rows; ++r) {
    const int v = r * rays.step;
    const auto* drow = depth.ptr<std::uint16_t>(v);
    const auto* crow = rgb.ptr<cv::Vec3b>(v);
    for (int col = 0; col < rays.cols; ++col) {
      const int u = col * rays.step;
      if (drow[u] == 0) continue;
      const cv::Point2f& ray = rays.rays[static_cast<std::size_t>(r) * rays.cols + col];
      const double z = drow[u] * scale;
      const Eigen::Vector3d p_cam(ray.x * z, ray.y * z, z);
      const double range = p_cam.norm();
      if (range < o.min_range) continue;
      const Eigen::Vector3d p = T * p_cam;
      ++out.raw;
      if (f.rays && r % rays.ray_every == 0 && col % rays.ray_every == 0) {
        out.scan.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                           static_cast<float>(p.z()));
      }
      if (range > cloud_range) continue;
      pcl::PointXYZRGB q;
      q.x = static_cast<float>(p.x());
      q.y = static_cast<float>(p.y());
      q.z = static_cast<float>(p.z());
      // Registered colour sits at the depth pixel; else where the colour pinhole sees the point.
      cv::Vec3b colour = crow[u];
      if (k.color) {
        const long uc = std::lround(k.color->cx + k.color->fx * p_cam.x() / z);
        const long vc = std::lround(k.color->cy + k.color->fy * p_cam.y() / z);
        if (uc < 0 || vc < 0 || uc >= rgb.cols || vc >= rgb.rows) continue;
        colour = rgb.at<cv::Vec3b>(static_cast<int>(vc), static_cast<int>(uc));
      }
      q.b = colour[0];
      q.g = colour[1];
      q.r = colour[2];
      cloud.push_back(q);
    }
  }
  VoxelFilter(cloud, o.cloud_voxel, out.cloud);
  if (o.discretize && f.rays) ComputeUpdate(tree, o, out);
  return out;
}

// Without discretize: one ray per point into the tree (the naive baseline).
void InsertRays(const FramePoints& f, const OctreeOptions& o, octomap::OcTree& tree) {
  for (const auto& p : f.scan) tree.insertRay(f.origin, p, o.max_range);
}

}  // namespace

bool OctreeOptions::IsValid(std::string* why) const {
  const OctreeOptions& o = *this;
  core::OptionChecks need("octree option ");
  need(o.resolution > 0.001 && o.resolution <= 10.0, "resolution must be in (0.001, 10] m");
  need(o.max_range > o.min_range && o.min_range >= 0.0, "max_range must exceed min_range >= 0");
  need(o.pixel_step >= 1, "pixel_step must be >= 1");
  need(o.ray_spacing >= 0.0 && o.ray_spacing <= 100.0, "ray_spacing must be in [0, 100] voxels");
  need(o.min_shift >= 0.0, "min_shift must be >= 0");
  need(o.cloud_min_shift >= 0.0, "cloud_min_shift must be >= 0");
  need(o.prob_hit > 0.5 && o.prob_hit < 1.0, "prob_hit must be in (0.5, 1)");
  need(o.prob_miss > 0.0 && o.prob_miss < 0.5, "prob_miss must be in (0, 0.5)");
  need(o.clamp_min > 0.0 && o.clamp_min < 0.5 && o.clamp_max > 0.5 && o.clamp_max < 1.0,
       "clamp_min must be in (0, 0.5) and clamp_max in (0.5, 1)");
  need(o.cloud_voxel > 0.0, "cloud_voxel must be > 0");
  need(o.cloud_max_range >= 0.0, "cloud_max_range must be >= 0 (0: max_range)");
  need(o.outlier_neighbours >= 0 && o.outlier_stddev > 0.0,
       "outlier_neighbours must be >= 0 and outlier_stddev > 0");
  need(o.band_max > o.band_min, "band_max must exceed band_min");
  need(o.max_pose_gap >= 0.0, "max_pose_gap must be >= 0");
  need(o.threads >= 0, "threads must be >= 0");
  return need.Passed(why);
}

std::vector<MapFrame> SelectMapFrames(const core::RgbdFrames& source,
                                      const core::Trajectory& T_map_camera,
                                      const std::vector<std::size_t>* keyframes,
                                      const OctreeOptions& options, std::size_t* repeating) {
  if (repeating) *repeating = 0;
  std::vector<bool> wanted(source.size(), keyframes == nullptr);
  if (keyframes) {
    for (std::size_t k : *keyframes) {
      if (k < wanted.size()) wanted[k] = true;
    }
  }
  std::vector<MapFrame> out;
  std::optional<std::size_t> last_rays;  // in `out`
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (!wanted[i]) continue;
    const double stamp = source.Stamp(i);
    const auto nearest = T_map_camera.Nearest(stamp);
    if (!nearest) break;
    const auto& sp = T_map_camera[*nearest];
    if (std::abs(sp.stamp - stamp) > options.max_pose_gap) continue;
    MapFrame m;
    m.index = i;
    m.stamp = stamp;
    m.T_map_camera = sp.pose;
    if (std::abs(sp.stamp - stamp) > 1e-6) {
      if (auto p = T_map_camera.At(stamp)) m.T_map_camera = *p;
    }
    // How far a reading within max_range could land from where it would from `from` (metres).
    auto shift = [&](const MapFrame& from) {
      const core::Pose3 d = from.T_map_camera.Inverse() * m.T_map_camera;
      return d.translation().norm() + d.Angle() * options.max_range;
    };
    if (!out.empty()) {
      m.rays = !last_rays || shift(out[*last_rays]) >= options.min_shift * options.resolution;
      if (!m.rays && shift(out.back()) < options.cloud_min_shift * options.resolution) {
        if (repeating) ++*repeating;
        continue;
      }
    }
    out.push_back(m);
    if (m.rays) last_rays = out.size() - 1;
  }
  return out;
}

OctreeResult BuildMaps(const core::RgbdFrames& source, const std::vector<MapFrame>& frames,
                       const core::CameraIntrinsics& camera, const OctreeOptions& o,
                       const core::ProgressFn& progress) {
  core::RequireValid(o);
  const auto t_start = Clock::now();
  OctreeResult result;
  result.tree = std::make_unique<octomap::OcTree>(o.resolution);
  octomap::OcTree& tree = *result.tree;
  tree.setProbHit(o.prob_hit);
  tree.setProbMiss(o.prob_miss);
  tree.setClampingThresMin(o.clamp_min);
  tree.setClampingThresMax(o.clamp_max);

  RayTable rays = MakeRayTable(camera, o.pixel_step);
  if (o.ray_spacing > 0.0) {
    rays.ray_every =
        std::max(1, static_cast<int>(std::floor(o.ray_spacing * o.resolution * camera.fx /
                                                (o.max_range * o.pixel_step))));
  }
  result.stats.ray_every = rays.ray_every;
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  // The frames' filtered clouds, voxel-gridded again as they come (voxel_accumulator.hpp).
  internal::VoxelAccumulator voxels(o.cloud_voxel);
  OctreeStats& s = result.stats;
  s.frames = frames.size();
  s.frames_octree = static_cast<std::size_t>(
      std::count_if(frames.begin(), frames.end(), [](const MapFrame& f) { return f.rays; }));

  // Chunks of frames loaded in parallel; each chunk is inserted in frame order on its own
  // thread while the next chunk loads (loading only reads the tree's key arithmetic, which
  // inserting does not change), so the serial insertion overlaps the parallel loading.
  const std::size_t chunk = static_cast<std::size_t>(4 * threads);
  std::vector<FramePoints> loading, inserting;
  std::size_t inserted = 0;
  std::future<void> insertion;
  internal::LogOddsMap log_odds(tree);
  auto insert_chunk = [&]() {
    const auto t_insert = Clock::now();
    for (FramePoints& f : inserting) {
      if (o.discretize) {
        log_odds.Apply(f.free_keys, f.occupied_keys);
      } else {
        InsertRays(f, o, tree);
      }
      if (progress) progress(++inserted, frames.size());
      s.points_inserted += o.discretize ? f.endpoints : f.scan.size();
      s.cloud_points_raw += f.raw;
      voxels.Add(f.cloud);
      pointcloud::ColorCloud().swap(f.cloud);
    }
    s.seconds_octree += Seconds(t_insert);
  };
  try {
    for (std::size_t begin = 0; begin < frames.size(); begin += chunk) {
      const std::size_t end = std::min(frames.size(), begin + chunk);
      loading.clear();
      loading.resize(end - begin);
      const auto t_load = Clock::now();
      std::atomic<std::size_t> next{begin};
      std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
      std::vector<std::thread> pool;
      for (int w = 0; w < threads; ++w) {
        pool.emplace_back([&, w]() {
          try {
            for (std::size_t i = next++; i < end; i = next++) {
              loading[i - begin] = LoadFrame(source, frames[i], camera, rays, tree, o);
            }
          } catch (...) {
            errors[static_cast<std::size_t>(w)] = std::current_exception();
            next = end;
          }
        });
      }
      for (auto& t : pool) t.join();
      for (auto& e : errors) {
        if (e) std::rethrow_exception(e);
      }
      s.seconds_loading += Seconds(t_load);
      if (insertion.valid()) insertion.get();
      std::swap(loading, inserting);
      insertion = std::async(std::launch::async, insert_chunk);
    }
    if (insertion.valid()) insertion.get();
  } catch (...) {
    if (insertion.valid()) insertion.wait();  // it uses this frame's locals
    throw;
  }
  const auto t_prune = Clock::now();
  if (o.discretize) log_odds.WriteTo(tree);
  log_odds = internal::LogOddsMap(tree);  // its memory, before the cloud's
  tree.updateInnerOccupancy();
  tree.prune();
  s.seconds_octree += Seconds(t_prune);
  for (auto it = tree.begin_leafs(), e = tree.end_leafs(); it != e; ++it) {
    if (tree.isNodeOccupied(*it)) {
      ++s.occupied_leaves;
    } else {
      ++s.free_leaves;
    }
  }

  const auto t_cloud = Clock::now();
  pointcloud::ColorCloud filtered = voxels.Centroids();
  s.cloud_points_voxel_input = voxels.points();
  voxels = internal::VoxelAccumulator(o.cloud_voxel);  // its memory, before the outlier filter's
  s.seconds_cloud_voxel = Seconds(t_cloud);
  if (o.outlier_neighbours > 0 &&
      filtered.size() > static_cast<std::size_t>(o.outlier_neighbours)) {
    result.cloud = pointcloud::RemoveStatisticalOutliers(std::move(filtered), o.outlier_neighbours,
                                                         o.outlier_stddev);
  } else {
    result.cloud = std::move(filtered);
  }
  result.cloud.width = static_cast<std::uint32_t>(result.cloud.size());
  result.cloud.height = 1;
  result.cloud.is_dense = true;
  s.cloud_points = result.cloud.size();
  s.seconds_cloud = Seconds(t_cloud);
  s.seconds_total = Seconds(t_start);
  return result;
}

core::OccupancyGrid ProjectOctree(const octomap::OcTree& tree, double band_min, double band_max) {
  const double res = tree.getResolution();
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  if (tree.size() == 0 || !(x1 > x0) || !(y1 > y0)) {
    return core::OccupancyGrid(1, 1, res, Eigen::Vector2d(0, 0), core::kUnknownOccupancy);
  }
  const double ox = std::floor(x0 / res + 1e-6) * res, oy = std::floor(y0 / res + 1e-6) * res;
  const int w = std::max(1, static_cast<int>(std::ceil((x1 - ox) / res - 1e-6)));
  const int h = std::max(1, static_cast<int>(std::ceil((y1 - oy) / res - 1e-6)));
  core::OccupancyGrid grid(w, h, res, Eigen::Vector2d(ox, oy), core::kUnknownOccupancy);
  const octomap::point3d lo(static_cast<float>(x0), static_cast<float>(y0),
                            static_cast<float>(band_min));
  const octomap::point3d hi(static_cast<float>(x1), static_cast<float>(y1),
                            static_cast<float>(band_max));
  for (auto it = tree.begin_leafs_bbx(lo, hi), e = tree.end_leafs_bbx(); it != e; ++it) {
    const double size = it.getSize();
    const double cz = it.getZ();
    if (cz + 0.5 * size <= band_min || cz - 0.5 * size >= band_max) continue;
    const bool occupied = tree.isNodeOccupied(*it);
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const int ix0 = static_cast<int>(std::floor((it.getX() - 0.5 * size - ox) / res + 0.5));
    const int iy0 = static_cast<int>(std::floor((it.getY() - 0.5 * size - oy) / res + 0.5));
    for (int dy = 0; dy < n; ++dy) {
      for (int dx = 0; dx < n; ++dx) {
        if (!grid.Contains(ix0 + dx, iy0 + dy)) continue;
        std::int8_t& cell = grid.at(ix0 + dx, iy0 + dy);
        if (occupied) {
          cell = 100;
        } else if (cell == core::kUnknownOccupancy) {
          cell = 0;
        }
      }
    }
  }
  return grid;
}

}  // namespace headway::octree
