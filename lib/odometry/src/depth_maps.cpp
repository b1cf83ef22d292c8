#include "depth_maps.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "headway/core/flat_map.hpp"

namespace headway::odometry::internal {

DepthLoader::DepthLoader(const core::CameraIntrinsics& k, double voxel, double max_depth,
                         double depth_noise)
    : k_(k), voxel_(voxel), max_depth_(max_depth), depth_noise_(depth_noise) {
  if (k.HasDistortion()) {
    const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
    const std::vector<double> dist(k.distortion.begin(), k.distortion.end());
    full_size_ = cv::Size(k.width, k.height);
    cv::Mat full_x, full_y;
    cv::initUndistortRectifyMap(K, dist, cv::noArray(), K, full_size_, CV_32FC1, full_x, full_y);
    // Nearest-neighbour remapping samples each output pixel from its own map entry alone, so
    // remapping only the pixels Build reads (2u, 2v) gives them the values the full remap did,
    // for a quarter of the work.
    map_x_.create(k.height / 2, k.width / 2, CV_32FC1);
    map_y_.create(k.height / 2, k.width / 2, CV_32FC1);
    for (int v = 0; v < map_x_.rows; ++v) {
      for (int u = 0; u < map_x_.cols; ++u) {
        map_x_.at<float>(v, u) = full_x.at<float>(2 * v, 2 * u);
        map_y_.at<float>(v, u) = full_y.at<float>(2 * v, 2 * u);
      }
    }
  }
}

DepthMaps DepthLoader::Build(const cv::Mat& raw) const {
  // The pixels (2u, 2v) of the undistorted image: remapped straight to half resolution, or
  // read every second pixel of an image without distortion.
  cv::Mat depth = raw;
  int stride = 2;
  if (!map_x_.empty() && raw.size() == full_size_) {
    cv::remap(raw, depth, map_x_, map_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    stride = 1;
  }
  DepthMaps m;
  const int w = raw.cols / 2, h = raw.rows / 2;
  m.camera = {static_cast<float>(k_.fx / 2),
              static_cast<float>(k_.fy / 2),
              static_cast<float>(k_.cx / 2),
              static_cast<float>(k_.cy / 2),
              w,
              h};
  m.surfels.assign(static_cast<std::size_t>(w) * h, Surfel{});
  const float scale = static_cast<float>(1.0 / k_.depth_scale);
  std::vector<float> raw_z(m.surfels.size(), 0.0f);
  for (int v = 0; v < h; ++v) {
    const auto* row = depth.ptr<std::uint16_t>(stride * v);
    for (int u = 0; u < w; ++u) {
      const float z = row[stride * u] * scale;
      if (z > 0.1f && z <= max_depth_) raw_z[static_cast<std::size_t>(v) * w + u] = z;
    }
  }
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float z = raw_z[i];
      if (z == 0.0f) continue;
      m.surfels[i].vertex = Eigen::Vector3f((u - m.camera.cx) / m.camera.fx * z,
                                            (v - m.camera.cy) / m.camera.fy * z, z);
    }
  }
  // Normals by central differences two pixels apart (exact on planes, halving the noise of
  // neighbours one pixel apart); none across depth discontinuities.
  constexpr int kStep = 2;
  auto at = [&](int u, int v) -> const Eigen::Vector3f& {
    return m.surfels[static_cast<std::size_t>(v) * w + u].vertex;
  };
  for (int v = kStep; v + kStep < h; ++v) {
    for (int u = kStep; u + kStep < w; ++u) {
      const auto& c = at(u, v);
      if (c.z() == 0) continue;
      const auto &l = at(u - kStep, v), &r = at(u + kStep, v), &d = at(u, v - kStep),
                 &b = at(u, v + kStep);
      if (l.z() == 0 || r.z() == 0 || d.z() == 0 || b.z() == 0) continue;
      const float jump = 0.05f * c.z();  // a depth discontinuity, not a slope
      if (std::abs(l.z() - c.z()) > jump || std::abs(r.z() - c.z()) > jump ||
          std::abs(d.z() - c.z()) > jump || std::abs(b.z() - c.z()) > jump) {
        continue;
      }
      Eigen::Vector3f n = (r - l).cross(b - d);
      const float norm = n.norm();
      if (norm <= 0) continue;
      n /= norm;
      if (n.dot(c) > 0) n = -n;
      m.surfels[static_cast<std::size_t>(v) * w + u].normal = n;
    }
  }
  // Source cloud: the first valid vertex (with a normal) of each voxel, in pixel order.
  core::FlatMap<std::uint64_t, char, core::Mix64Hash> seen(m.surfels.size() / 4);
  const float inv = static_cast<float>(1.0 / voxel_);
  for (const Surfel& s : m.surfels) {
    if (s.normal.isZero()) continue;
    const Eigen::Vector3f& p = s.vertex;
    const auto kx = static_cast<std::int64_t>(std::floor(p.x() * inv)) + (1 << 20);
    const auto ky = static_cast<std::int64_t>(std::floor(p.y() * inv)) + (1 << 20);
    const auto kz = static_cast<std::int64_t>(std::floor(p.z() * inv));
    const std::uint64_t key = (static_cast<std::uint64_t>(kx) << 42) ^
                              (static_cast<std::uint64_t>(ky) << 21) ^
                              static_cast<std::uint64_t>(kz);
    if (seen.Insert(key)) {
      m.cloud.push_back(p);
      m.cloud_normals.push_back(s.normal);
    }
  }
  return m;
}

}  // namespace headway::odometry::internal
