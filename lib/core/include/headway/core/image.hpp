#pragma once
// Images as the stages exchange them: row-major, channels interleaved, rows unpadded. A stage
// that uses OpenCV wraps `data` in a cv::Mat header inside its own .cpp files.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace headway::core {

template <typename T, int Channels>
struct Image {
  int width = 0, height = 0;  // pixels
  std::vector<T> data;        // height rows of width * Channels values

  Image() = default;
  Image(int w, int h, T fill = T{})
      : width(w), height(h), data(static_cast<std::size_t>(w) * h * Channels, fill) {}
  bool empty() const { return data.empty(); }
  T* Row(int v) { return data.data() + static_cast<std::size_t>(v) * width * Channels; }
  const T* Row(int v) const { return data.data() + static_cast<std::size_t>(v) * width * Channels; }
};

using GrayImage = Image<std::uint8_t, 1>;
using ColorImage = Image<std::uint8_t, 3>;   // B, G, R
using DepthImage = Image<std::uint16_t, 1>;  // CameraIntrinsics::depth_scale per metre, 0 = none

}  // namespace headway::core
