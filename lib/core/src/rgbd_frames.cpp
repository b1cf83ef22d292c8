#include "headway/core/rgbd_frames.hpp"

#include <string>

#include "headway/core/error.hpp"

namespace headway::core {

GrayImage RgbdImages::Gray(std::size_t i) const {
  const ColorImage& color = frames_.at(i).color;
  GrayImage gray(color.width, color.height);
  for (std::size_t p = 0; p < gray.data.size(); ++p) {
    const std::uint8_t* bgr = color.data.data() + 3 * p;
    // libpng's conversion for 0.299 R + 0.587 G + 0.114 B (weights in 1/32768, truncated), so
    // that frames in memory give the features their PNG files give (io::ReadImage, kGray).
    gray.data[p] =
        static_cast<std::uint8_t>((9797 * bgr[2] + 19234 * bgr[1] + 3737 * bgr[0]) >> 15);
  }
  return gray;
}

ColorImage RgbdImages::Color(std::size_t i) const {
  const ColorImage& c = frames_.at(i).color;
  if (c.empty()) throw DataError(ColorName(i), "", "no colour image");
  return c;
}

DepthImage RgbdImages::Depth(std::size_t i) const {
  const DepthImage& d = frames_.at(i).depth;
  if (d.empty()) throw DataError(DepthName(i), "", "no depth image");
  return d;
}

std::filesystem::path RgbdImages::ColorName(std::size_t i) const {
  return "frame " + std::to_string(i) + " colour";
}

std::filesystem::path RgbdImages::DepthName(std::size_t i) const {
  return "frame " + std::to_string(i) + " depth";
}

}  // namespace headway::core
