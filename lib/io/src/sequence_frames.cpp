#include "headway/io/sequence_frames.hpp"

#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"

namespace headway::io {
namespace {

cv::Mat ReadColour(const std::filesystem::path& file, ImageMode mode) {
  cv::Mat image = ReadImage(file, mode);
  if (image.empty()) throw DataError(file, "", "cannot read the colour image");
  return image;
}

}  // namespace

core::GrayImage SequenceFrames::Gray(std::size_t i) const {
  return ToGrayImage(ReadColour(sequence_.frames.at(i).rgb, ImageMode::kGray));
}

core::ColorImage SequenceFrames::Color(std::size_t i) const {
  return ToColorImage(ReadColour(sequence_.frames.at(i).rgb, ImageMode::kColor));
}

core::DepthImage SequenceFrames::Depth(std::size_t i) const {
  const std::filesystem::path& file = sequence_.frames.at(i).depth;
  cv::Mat raw = ReadImage(file, ImageMode::kUnchanged);
  if (raw.empty()) throw DataError(file, "", "cannot read the depth image");
  if (raw.type() != CV_16UC1) {
    throw DataError(file, "", "depth must be a 16-bit single-channel image");
  }
  return ToDepthImage(raw);
}

}  // namespace headway::io
