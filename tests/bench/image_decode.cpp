// Benchmark: milliseconds to read and decode each colour and depth image of a sequence with
// io::ReadImage (the decoder every stage uses), one thread. Prints, never fails on a figure.
//   headway_bench_decode SEQ

#include <chrono>
#include <cstdio>
#include <exception>

#include "headway/io/image_io.hpp"
#include "headway/io/sequence.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: headway_bench_decode SEQ\n");
    return 2;
  }
  try {
    using Clock = std::chrono::steady_clock;
    const auto seq = headway::io::ReadSequence(argv[1]);
    double color_s = 0, gray_s = 0, depth_s = 0;
    for (const auto& f : seq.frames) {
      auto t0 = Clock::now();
      const cv::Mat c = headway::io::ReadImage(f.rgb, headway::io::ImageMode::kColor);
      auto t1 = Clock::now();
      const cv::Mat g = headway::io::ReadImage(f.rgb, headway::io::ImageMode::kGray);
      auto t2 = Clock::now();
      const cv::Mat d = headway::io::ReadImage(f.depth, headway::io::ImageMode::kUnchanged);
      auto t3 = Clock::now();
      if (c.empty() || g.empty() || d.empty()) throw std::runtime_error("unreadable frame");
      color_s += std::chrono::duration<double>(t1 - t0).count();
      gray_s += std::chrono::duration<double>(t2 - t1).count();
      depth_s += std::chrono::duration<double>(t3 - t2).count();
    }
    const double n = static_cast<double>(seq.frames.size());
    std::printf("decode: %zu frames, colour %.2f ms, grey %.2f ms, depth %.2f ms per frame\n",
                seq.frames.size(), 1e3 * color_s / n, 1e3 * gray_s / n, 1e3 * depth_s / n);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "headway_bench_decode: %s\n", e.what());
    return 1;
  }
  return 0;
}
