#pragma once
// The RGB-D frames of a recording as the stages read them: by index, in time order. Stages do
// not open files: io::SequenceFrames serves a sequence folder, RgbdImages frames held in memory
// (tests, the simulator), RgbdFrameSubset some frames of another source.

#include <cstddef>
#include <filesystem>
#include <vector>

#include "headway/core/image.hpp"

namespace headway::core {

// Contract: const methods are safe to call from several threads at once. An image that cannot
// be served is a DataError naming it (ColorName / DepthName).
class RgbdFrames {
 public:
  virtual ~RgbdFrames() = default;
  virtual std::size_t size() const = 0;
  // The colour image's stamp, seconds: the frame's stamp in every output.
  virtual double Stamp(std::size_t i) const = 0;
  // The colour image in grey levels (0.299 R + 0.587 G + 0.114 B).
  virtual GrayImage Gray(std::size_t i) const = 0;
  virtual ColorImage Color(std::size_t i) const = 0;
  // The depth image as stored.
  virtual DepthImage Depth(std::size_t i) const = 0;
  // What messages call the images (a file, or "frame N colour").
  virtual std::filesystem::path ColorName(std::size_t i) const = 0;
  virtual std::filesystem::path DepthName(std::size_t i) const = 0;
};

// Frames held in memory.
class RgbdImages : public RgbdFrames {
 public:
  struct Frame {
    double stamp = 0.0;  // seconds
    ColorImage color;
    DepthImage depth;
  };
  RgbdImages() = default;
  explicit RgbdImages(std::vector<Frame> frames) : frames_(std::move(frames)) {}
  void Add(Frame frame) { frames_.push_back(std::move(frame)); }

  std::size_t size() const override { return frames_.size(); }
  double Stamp(std::size_t i) const override { return frames_.at(i).stamp; }
  GrayImage Gray(std::size_t i) const override;
  ColorImage Color(std::size_t i) const override;
  DepthImage Depth(std::size_t i) const override;
  std::filesystem::path ColorName(std::size_t i) const override;
  std::filesystem::path DepthName(std::size_t i) const override;

 private:
  std::vector<Frame> frames_;
};

// Some frames of another source, renumbered 0..index.size()-1; `base` must outlive it.
class RgbdFrameSubset : public RgbdFrames {
 public:
  RgbdFrameSubset(const RgbdFrames& base, std::vector<std::size_t> index)
      : base_(base), index_(std::move(index)) {}
  std::size_t size() const override { return index_.size(); }
  double Stamp(std::size_t i) const override { return base_.Stamp(index_.at(i)); }
  GrayImage Gray(std::size_t i) const override { return base_.Gray(index_.at(i)); }
  ColorImage Color(std::size_t i) const override { return base_.Color(index_.at(i)); }
  DepthImage Depth(std::size_t i) const override { return base_.Depth(index_.at(i)); }
  std::filesystem::path ColorName(std::size_t i) const override {
    return base_.ColorName(index_.at(i));
  }
  std::filesystem::path DepthName(std::size_t i) const override {
    return base_.DepthName(index_.at(i));
  }

 private:
  const RgbdFrames& base_;
  std::vector<std::size_t> index_;
};

}  // namespace headway::core
