#include "sim_frames.hpp"

#include <utility>
#include <vector>

#include "headway/io/image_io.hpp"

namespace headway::testing {

SimulatedFrames RenderInMemory(const sim::SimOptions& options) {
  SimulatedFrames out;
  out.recording = sim::PlanRecording(options);
  std::vector<core::RgbdImages::Frame> frames(out.recording.stamps.size());
  sim::RenderFrames(
      options, out.recording, [&](std::size_t k, const cv::Mat& colour, const cv::Mat& depth) {
        frames[k] = {out.recording.stamps[k], io::ToColorImage(colour), io::ToDepthImage(depth)};
      });
  out.frames = core::RgbdImages(std::move(frames));
  return out;
}

}  // namespace headway::testing
