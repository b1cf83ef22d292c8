#pragma once
// A colour keypoint lifted to 3D with the depth image: used by `extract`, and by the colour
// camera's self-calibration, which lifts the same keypoints through trial pinholes.

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>

#include "headway/core/camera.hpp"
#include "headway/features/extract.hpp"

namespace headway::features {

class KeypointLifter {
 public:
  // `camera` as ExtractOptions and the sequence give it; options: depth_window, min/max_depth.
  KeypointLifter(const core::CameraIntrinsics& camera, const ExtractOptions& options);
  // The same depth camera with another colour pinhole (shares the distortion map).
  KeypointLifter WithColor(const core::Pinhole& color) const;

  // The keypoint at undistorted colour pixel (u, v), whose detected (distorted) pixel is `raw`,
  // in the camera frame (metres), or NaN where the depth has no reading near it.
  // Registered depth is looked up at `raw`. Unregistered depth (a colour pinhole is set): where
  // the ray through the colour pinhole meets the depth image (distorted like the colour image
  // when the camera has distortion); the point lies on that ray.
  // `depth`: the frame's 16-bit depth image.
  Eigen::Vector3f Lift(const cv::Mat& depth, float u, float v, cv::Point2f raw) const;

 private:
  // Depth (metres) at `pt`: bilinear between the four surrounding readings when they are valid
  // and on one surface (a sloping floor changes by centimetres per pixel), else the valid
  // reading nearest to `pt` within the window; 0 when none.
  double DepthAt(const cv::Mat& depth, const cv::Point2f& pt) const;

  // With distortion: the distorted depth pixel of each undistorted one, for unregistered depth
  // (registered depth is looked up at the detected pixel). Made on first use (thread-safe; 4-7 ms
  // at 640 x 480) and shared by copies: WithColor's lifters of the colour-focal search use one.
  struct DistortionMap {
    std::once_flag made;
    cv::Mat x, y;
  };
  const DistortionMap& Map() const;

  core::CameraIntrinsics k_;
  std::shared_ptr<DistortionMap> map_;  // null without distortion
  int window_;
  double min_depth_, max_depth_;
};

}  // namespace headway::features
