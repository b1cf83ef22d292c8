#pragma once
// A depth image prepared for ICP: undistorted, at half resolution, as vertex and normal maps,
// plus the voxel-downsampled cloud used as ICP source.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "headway/core/camera.hpp"
#include "headway/core/image.hpp"

namespace headway::odometry::internal {

// Pinhole model of the half-resolution maps (the undistorted image's intrinsics halved).
struct HalfCamera {
  float fx, fy, cx, cy;
  int width, height;
};

// A half-resolution pixel's vertex (camera frame, metres; z = 0 where invalid) and normal
// (unit, facing the camera; zero where invalid), side by side: ICP reads both of the pixel a
// point projects to, one cache line where two arrays took two.
struct Surfel {
  Eigen::Vector3f vertex = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
};

struct DepthMaps {
  HalfCamera camera;
  std::vector<Surfel> surfels;                 // row-major, camera.width x camera.height
  std::vector<Eigen::Vector3f> cloud;          // voxel-downsampled valid vertices
  std::vector<Eigen::Vector3f> cloud_normals;  // their normals
};

// A cv::Mat header on the image's data (CV_16UC1), valid while `depth` lives.
inline cv::Mat DepthView(const core::DepthImage& depth) {
  return cv::Mat(depth.height, depth.width, CV_16UC1,
                 const_cast<std::uint16_t*>(depth.data.data()));
}

class DepthLoader {
 public:
  // depth_noise: sigma = depth_noise * z^2 (metres), for judging plane fits.
  DepthLoader(const core::CameraIntrinsics& intrinsics, double voxel, double max_depth,
              double depth_noise);
  // From a depth image as stored (CV_16UC1, distorted).
  DepthMaps Build(const cv::Mat& depth_image) const;
  DepthMaps Build(const core::DepthImage& depth) const { return Build(DepthView(depth)); }

 private:
  core::CameraIntrinsics k_;
  double voxel_, max_depth_, depth_noise_;
  // Undistortion remap at the half resolution the maps use (the full-resolution map's every
  // second pixel, so the same samples), empty without distortion; for images of full_size_.
  cv::Mat map_x_, map_y_;
  cv::Size full_size_;
};

}  // namespace headway::odometry::internal
