#pragma once
// The RGB-D frames of a recording as the stages read them: by index, in time order. Stages do
// not open files: io::SequenceFrames serves a sequence folder, RgbdImages frames held in memory
// (tests, the simulator), RgbdFrameSubset some frames of another source.

#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

namespace headway::core {

// Contract: const methods are safe to call from several threads at once; each returns a new
// image (or one its caller may not modify). An image that cannot be served, or is not of the
// type stated, is a DataError naming it (ColorName / DepthName).
class RgbdFrames {
 public:
  virtual ~RgbdFrames() = default;
  virtual std::size_t size() const = 0;
  // The colour image's stamp, seconds: the frame's stamp in every output.
  virtual double Stamp(std::size_t i) const = 0;
  // The colour image as 8-bit grey, 1 channel (0.299 R + 0.587 G + 0.114 B).
  virtual cv::Mat Gray(std::size_t i) const = 0;
  // The colour image, 8-bit, 3 channels, BGR.
  virtual cv::Mat Color(std::size_t i) const = 0;
  // The depth image as stored: 16-bit, 1 channel, CameraIntrinsics::depth_scale per metre,
  // 0 where there is no reading.
  virtual cv::Mat Depth(std::size_t i) const = 0;
  // What messages call the images (a file, or "frame N colour").
  virtual std::filesystem::path ColorName(std::size_t i) const = 0;
  virtual std::filesystem::path DepthName(std::size_t i) const = 0;
};

// Frames held in memory.
class RgbdImages : public RgbdFrames {
 public:
  struct Frame {
    double stamp = 0.0;  // seconds
    cv::Mat color;       // CV_8UC3, BGR
    cv::Mat depth;       // CV_16UC1
  };
  RgbdImages() = default;
  explicit RgbdImages(std::vector<Frame> frames) : frames_(std::move(frames)) {}
  void Add(Frame frame) { frames_.push_back(std::move(frame)); }

  std::size_t size() const override { return frames_.size(); }
  double Stamp(std::size_t i) const override { return frames_.at(i).stamp; }
  cv::Mat Gray(std::size_t i) const override;
  cv::Mat Color(std::size_t i) const override;
  cv::Mat Depth(std::size_t i) const override;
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
  cv::Mat Gray(std::size_t i) const override { return base_.Gray(index_.at(i)); }
  cv::Mat Color(std::size_t i) const override { return base_.Color(index_.at(i)); }
  cv::Mat Depth(std::size_t i) const override { return base_.Depth(index_.at(i)); }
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
