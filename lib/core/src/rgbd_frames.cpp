#include "headway/core/rgbd_frames.hpp"

#include <string>

#include "headway/core/error.hpp"

namespace headway::core {

cv::Mat RgbdImages::Gray(std::size_t i) const {
  const cv::Mat color = Color(i);
  cv::Mat gray(color.size(), CV_8UC1);
  for (int v = 0; v < color.rows; ++v) {
    const auto* in = color.ptr<cv::Vec3b>(v);
    auto* out = gray.ptr<std::uint8_t>(v);
    for (int u = 0; u < color.cols; ++u) {
      // BGR; the weights in thousandths, rounded.
      out[u] = static_cast<std::uint8_t>((114 * in[u][0] + 587 * in[u][1] + 299 * in[u][2] + 500) /
                                         1000);
    }
  }
  return gray;
}

cv::Mat RgbdImages::Color(std::size_t i) const {
  const cv::Mat& c = frames_.at(i).color;
  if (c.empty() || c.type() != CV_8UC3) {
    throw DataError(ColorName(i), "", "the colour image must be 8-bit with 3 channels");
  }
  return c;
}

cv::Mat RgbdImages::Depth(std::size_t i) const {
  const cv::Mat& d = frames_.at(i).depth;
  if (d.empty() || d.type() != CV_16UC1) {
    throw DataError(DepthName(i), "", "depth must be a 16-bit single-channel image");
  }
  return d;
}

std::filesystem::path RgbdImages::ColorName(std::size_t i) const {
  return "frame " + std::to_string(i) + " colour";
}

std::filesystem::path RgbdImages::DepthName(std::size_t i) const {
  return "frame " + std::to_string(i) + " depth";
}

}  // namespace headway::core
