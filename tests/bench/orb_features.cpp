// Benchmark: ORB keypoints per frame of a sequence (cv::ORB, 1000 features, 8 levels, 1.2),
// the figure the simulator must reach (>= 500 on >= 95 % of frames). Prints, never fails on a
// figure.
//   headway_bench_orb SEQ [STEP]

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "headway/io/sequence.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: headway_bench_orb SEQ [STEP]\n");
    return 2;
  }
  try {
    const auto seq = headway::io::ReadSequence(argv[1]);
    const std::size_t step = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 1;
    auto orb = cv::ORB::create(1000, 1.2f, 8);
    std::size_t frames = 0, rich = 0, total = 0, least = ~0ul;
    for (std::size_t i = 0; i < seq.frames.size(); i += std::max<std::size_t>(1, step)) {
      std::vector<cv::KeyPoint> keypoints;
      orb->detect(cv::imread(seq.frames[i].rgb.string(), cv::IMREAD_GRAYSCALE), keypoints);
      ++frames;
      total += keypoints.size();
      rich += keypoints.size() >= 500;
      least = std::min(least, keypoints.size());
    }
    std::printf("orb: %zu frames, mean %.0f keypoints, min %zu, >= 500 on %.1f %% of frames\n",
                frames, static_cast<double>(total) / frames, least, 100.0 * rich / frames);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "headway_bench_orb: %s\n", e.what());
    return 1;
  }
  return 0;
}
