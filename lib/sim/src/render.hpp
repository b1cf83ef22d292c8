#pragma once
// Rendering a colour and a depth image of the scene, and laser scans.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "headway/core/camera.hpp"
#include "headway/core/pose.hpp"
#include "headway/core/scan.hpp"
#include "headway/sim/options.hpp"
#include "headway/sim/scene.hpp"
#include "texture.hpp"
#include "visibility.hpp"

namespace headway::sim::internal {

// Unit ray directions in the camera frame for every pixel of the distorted image, row-major.
std::vector<Eigen::Vector3f> PixelRays(const core::CameraIntrinsics& camera);

struct RenderedFrame {
  cv::Mat colour;  // CV_8UC3, BGR
  cv::Mat depth;   // CV_16UC1, value = metres * depth_scale, 0 = no reading
};

struct RenderContext {
  const Scene& scene;
  const Texturer& texturer;
  const std::vector<Eigen::Vector3f>& rays;
  const core::CameraIntrinsics& camera;
  const CameraOptions& camera_options;
  const LightingOptions& lighting;
};

// T_W_camera: camera pose in the scene's frame. `seed` drives the noise of this frame only.
// `visibility` is scratch space (one per thread) built for ctx.rays.
RenderedFrame RenderFrame(const RenderContext& ctx, VisibilityBuffer& visibility,
                          const core::Pose3& T_W_camera, std::uint64_t seed);

// One scan from the laser at T_W_laser (x forward, y left, z up).
core::LaserScan ScanLaser(const Scene& scene, const LaserOptions& options,
                          const core::Pose3& T_W_laser, double stamp, std::uint64_t seed);

}  // namespace headway::sim::internal
