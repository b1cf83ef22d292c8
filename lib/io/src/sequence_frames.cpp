#include "headway/io/sequence_frames.hpp"

#include <algorithm>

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

bool DepthCache::Find(const std::filesystem::path& file, core::DepthImage& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = images_.find(file);
  if (it == images_.end()) return false;
  const Held& held = it->second;
  out.width = held.width;
  out.height = held.height;
  out.data.assign(held.pixels, held.pixels + held.count);
  ++hits_;
  return true;
}

void DepthCache::Offer(const std::filesystem::path& file, const core::DepthImage& image) {
  // Chunks of 32 M pixels (64 MB: a hundred 640 x 480 images), or one image if larger.
  constexpr std::size_t kChunkPixels = std::size_t{32} << 20;
  const std::size_t count = image.data.size();
  const std::size_t size = count * sizeof(std::uint16_t);
  std::lock_guard<std::mutex> lock(mutex_);
  if (bytes_ + size > budget_ || images_.count(file)) return;
  if (chunks_.empty() || chunks_.back().capacity() - chunks_.back().size() < count) {
    chunks_.emplace_back();
    chunks_.back().reserve(std::max(kChunkPixels, count));
  }
  Chunk& chunk = chunks_.back();
  const std::size_t at = chunk.size();
  chunk.insert(chunk.end(), image.data.begin(), image.data.end());  // within capacity: no move
  images_.emplace(file, Held{image.width, image.height, chunk.data() + at, count});
  bytes_ += size;
}

std::size_t DepthCache::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}

std::size_t DepthCache::hits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hits_;
}

core::DepthImage SequenceFrames::Depth(std::size_t i) const {
  const std::filesystem::path& file = sequence_.frames.at(i).depth;
  core::DepthImage image;
  if (cache_ && cache_->Find(file, image)) return image;
  cv::Mat raw = ReadImage(file, ImageMode::kUnchanged);
  if (raw.empty()) throw DataError(file, "", "cannot read the depth image");
  if (raw.type() != CV_16UC1) {
    throw DataError(file, "", "depth must be a 16-bit single-channel image");
  }
  image = ToDepthImage(raw);
  if (cache_) cache_->Offer(file, image);
  return image;
}

}  // namespace headway::io
