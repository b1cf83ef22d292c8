#include "headway/features/lift.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <opencv2/calib3d.hpp>

namespace headway::features {

KeypointLifter::KeypointLifter(const core::CameraIntrinsics& camera, const ExtractOptions& options)
    : k_(camera),
      window_(options.depth_window),
      min_depth_(options.min_depth),
      max_depth_(options.max_depth) {
  if (k_.HasDistortion()) map_ = std::make_shared<DistortionMap>();
}

const KeypointLifter::DistortionMap& KeypointLifter::Map() const {
  std::call_once(map_->made, [this] {
    const cv::Matx33d K(k_.fx, 0, k_.cx, 0, k_.fy, k_.cy, 0, 0, 1);
    const std::vector<double> dist(k_.distortion.begin(), k_.distortion.end());
    cv::initUndistortRectifyMap(K, dist, cv::noArray(), K, cv::Size(k_.width, k_.height), CV_32FC1,
                                map_->x, map_->y);
  });
  return *map_;
}

KeypointLifter KeypointLifter::WithColor(const core::Pinhole& color) const {
  KeypointLifter out(*this);
  out.k_.color = color;
  return out;
}

Eigen::Vector3f KeypointLifter::Lift(const cv::Mat& depth, float u, float v,
                                     cv::Point2f raw) const {
  cv::Point2f at = raw;
  core::Pinhole ray{k_.fx, k_.fy, k_.cx, k_.cy};
  if (k_.color) {
    ray = *k_.color;
    at.x = static_cast<float>(k_.cx + (u - ray.cx) * k_.fx / ray.fx);
    at.y = static_cast<float>(k_.cy + (v - ray.cy) * k_.fy / ray.fy);
    if (map_) {
      // The map is smooth: its value at the nearest pixel, moved by the remainder.
      const DistortionMap& map = Map();
      const int iu = static_cast<int>(std::lround(at.x)), iv = static_cast<int>(std::lround(at.y));
      if (iu < 0 || iv < 0 || iu >= map.x.cols || iv >= map.x.rows) {
        return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
      }
      at = cv::Point2f(map.x.at<float>(iv, iu) + (at.x - static_cast<float>(iu)),
                       map.y.at<float>(iv, iu) + (at.y - static_cast<float>(iv)));
    }
  }
  const double z = DepthAt(depth, at);
  if (!(z > 0)) return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  return Eigen::Vector3f(static_cast<float>((u - ray.cx) / ray.fx * z),
                         static_cast<float>((v - ray.cy) / ray.fy * z), static_cast<float>(z));
}

double KeypointLifter::DepthAt(const cv::Mat& depth, const cv::Point2f& pt) const {
  const double s = 1.0 / k_.depth_scale;
  const int ub = static_cast<int>(std::floor(pt.x)), vb = static_cast<int>(std::floor(pt.y));
  if (ub >= 0 && vb >= 0 && ub + 1 < depth.cols && vb + 1 < depth.rows) {
    const double z00 = depth.at<std::uint16_t>(vb, ub) * s,
                 z10 = depth.at<std::uint16_t>(vb, ub + 1) * s;
    const double z01 = depth.at<std::uint16_t>(vb + 1, ub) * s,
                 z11 = depth.at<std::uint16_t>(vb + 1, ub + 1) * s;
    const double lo = std::min({z00, z10, z01, z11}), hi = std::max({z00, z10, z01, z11});
    if (lo >= min_depth_ && hi <= max_depth_ && hi - lo < 0.03 * lo) {
      const double fx = pt.x - ub, fy = pt.y - vb;
      return (1 - fy) * ((1 - fx) * z00 + fx * z10) + fy * ((1 - fx) * z01 + fx * z11);
    }
  }
  const int u0 = static_cast<int>(std::lround(pt.x)), v0 = static_cast<int>(std::lround(pt.y));
  double best_d2 = 1e9, z = 0.0;
  for (int dv = -window_; dv <= window_; ++dv) {
    for (int du = -window_; du <= window_; ++du) {
      const int u = u0 + du, v = v0 + dv;
      if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
      const double value = depth.at<std::uint16_t>(v, u) * s;
      if (value < min_depth_ || value > max_depth_) continue;
      const double d2 = du * du + dv * dv;
      if (d2 < best_d2) {
        best_d2 = d2;
        z = value;
      }
    }
  }
  return z;
}

}  // namespace headway::features
