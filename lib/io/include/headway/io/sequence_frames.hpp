#pragma once
// A sequence folder's frames served to the stages (core::RgbdFrames): images read from their
// files on each call.

#include "headway/core/rgbd_frames.hpp"
#include "headway/io/sequence.hpp"

namespace headway::io {

class SequenceFrames : public core::RgbdFrames {
 public:
  // `sequence` must outlive this.
  explicit SequenceFrames(const Sequence& sequence) : sequence_(sequence) {}

  std::size_t size() const override { return sequence_.frames.size(); }
  double Stamp(std::size_t i) const override { return sequence_.frames.at(i).rgb_stamp; }
  // DataError "cannot read the colour image" / "cannot read the depth image" for a missing,
  // truncated or corrupt file, "depth must be a 16-bit single-channel image" for another type.
  core::GrayImage Gray(std::size_t i) const override;
  core::ColorImage Color(std::size_t i) const override;
  core::DepthImage Depth(std::size_t i) const override;
  std::filesystem::path ColorName(std::size_t i) const override {
    return sequence_.frames.at(i).rgb;
  }
  std::filesystem::path DepthName(std::size_t i) const override {
    return sequence_.frames.at(i).depth;
  }

 private:
  const Sequence& sequence_;
};

}  // namespace headway::io
