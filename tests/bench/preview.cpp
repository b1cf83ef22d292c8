// Tool: a frame of a sequence as one picture, colour beside colour-mapped depth (0 to 8 m,
// black = no reading), for docs/images and for looking at simulator output.
//   headway_preview SEQ FRAME_INDEX OUT.png

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "headway/io/sequence.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: headway_preview SEQ FRAME_INDEX OUT.png\n");
    return 2;
  }
  try {
    const auto seq = headway::io::ReadSequence(argv[1]);
    const std::size_t i = std::strtoul(argv[2], nullptr, 10);
    if (i >= seq.frames.size()) throw std::runtime_error("frame index out of range");
    const cv::Mat colour = cv::imread(seq.frames[i].rgb.string(), cv::IMREAD_COLOR);
    const cv::Mat depth = cv::imread(seq.frames[i].depth.string(), cv::IMREAD_UNCHANGED);
    cv::Mat scaled, mapped;
    depth.convertTo(scaled, CV_8U, 255.0 / (8.0 * seq.camera.intrinsics.depth_scale));
    cv::applyColorMap(scaled, mapped, cv::COLORMAP_TURBO);
    mapped.setTo(cv::Scalar(0, 0, 0), depth == 0);
    cv::Mat both;
    cv::hconcat(colour, mapped, both);
    if (!cv::imwrite(argv[3], both)) throw std::runtime_error("cannot write the picture");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "headway_preview: %s\n", e.what());
    return 1;
  }
  return 0;
}
