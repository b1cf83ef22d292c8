// headway_bench_octree SEQ POSES [FRAMES]: octree building at 5 cm on the first FRAMES frames
// (default 100), naive per-point ray insertion against discretised insertion, in one run.
// Prints frames per second of each and their ratio; a measurement, not a test.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "headway/core/frames.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/octree/octree_map.hpp"

using namespace headway;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: headway_bench_octree SEQ POSES [FRAMES]\n";
    return 2;
  }
  try {
    const io::Sequence seq = io::ReadSequence(argv[1]);
    const auto poses = core::CameraTrajectoryInMapFrame(io::ReadTumTrajectory(argv[2]),
                                                        seq.camera.mounting.T_body_camera);
    octree::OctreeOptions o;
    auto frames = octree::SelectMapFrames(io::SequenceFrames(seq), poses, nullptr, o);
    const std::size_t n = argc > 3 ? std::stoul(argv[3]) : 100;
    if (frames.size() > n) frames.resize(n);
    double fps[2];
    for (int naive = 0; naive < 2; ++naive) {
      o.discretize = naive == 0;
      const auto r = octree::BuildMaps(io::SequenceFrames(seq), frames, seq.camera.intrinsics, o);
      fps[naive] = frames.size() / r.stats.seconds_total;
      std::printf(
          "%s: %zu frames, %.2f s (loading %.2f, octree %.2f, cloud %.2f), %.2f frames/s, "
          "%zu points inserted, %zu occupied leaves\n",
          naive ? "naive per-point insertRay" : "discretised (parallel ray keys)", frames.size(),
          r.stats.seconds_total, r.stats.seconds_loading, r.stats.seconds_octree,
          r.stats.seconds_cloud, fps[naive], r.stats.points_inserted, r.stats.occupied_leaves);
    }
    std::printf("speed-up of discretised over naive: %.1fx\n", fps[0] / fps[1]);
  } catch (const std::exception& e) {
    std::cerr << "headway_bench_octree: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
