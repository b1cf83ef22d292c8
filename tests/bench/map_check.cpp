// headway_map_check SEQ WS [POSES [CONFIG]]: the octree stage's figures against the simulator's
// true surfaces. Rebuilds the maps with WS's poses (default WS/trajectory.txt, else odometry.txt)
// and checks them with rays cast at the true poses. Prints `key: value` lines; a measurement,
// not a test.

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "headway/core/frames.hpp"
#include "headway/io/config.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/octree/octree_map.hpp"
#include "map_truth.hpp"

using namespace headway;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: headway_map_check SEQ WS [POSES [OCTREE_CONFIG]]\n";
    return 2;
  }
  try {
    const fs::path seq_dir = argv[1], ws = argv[2];
    const fs::path poses = argc > 3                            ? fs::path(argv[3])
                           : fs::exists(ws / "trajectory.txt") ? ws / "trajectory.txt"
                                                               : ws / "odometry.txt";
    const io::Sequence seq = io::ReadSequence(seq_dir);
    octree::OctreeOptions options;
    if (argc > 4) {
      io::ConfigReader reader(argv[4]);
      octree::Fields(reader, options);
      reader.Finish();
    }
    const auto estimated = core::CameraTrajectoryInMapFrame(io::ReadTumTrajectory(poses),
                                                            seq.camera.mounting.T_body_camera);
    const auto frames =
        octree::SelectMapFrames(io::SequenceFrames(seq), estimated, nullptr, options);
    const auto maps =
        octree::BuildMaps(io::SequenceFrames(seq), frames, seq.camera.intrinsics, options);
    const auto true_frames =
        octree::SelectMapFrames(io::SequenceFrames(seq), *seq.groundtruth, nullptr, options);
    const auto scene = testing::ReadMapScene(seq_dir);
    const auto f = testing::CheckMapsAgainstScene(scene, true_frames, seq.camera.intrinsics,
                                                  options, *maps.tree, maps.cloud);
    if (const char* dump = std::getenv("HEADWAY_FAR_POINTS")) {
      // The far points as text, x y z a line (map frame), to look at where they lie.
      FILE* out = std::fopen(dump, "w");
      for (const auto& p : f.far_points) std::fprintf(out, "%.3f %.3f %.3f\n", p.x(), p.y(), p.z());
      if (out) std::fclose(out);
    }
    std::printf(
        "poses: %s\nframes: %zu\noccupied_voxels: %zu\nnear_surface_pct: %.2f\n"
        "observed_surface_voxels: %zu\nobserved_occupied_pct: %.2f\n"
        "cloud_points: %zu\ncloud_rms_m: %.4f\ncloud_far_pct: %.2f\ncloud_rms_near_m: %.4f\n"
        "seconds_build: %.2f\n",
        poses.string().c_str(), frames.size(), f.occupied_voxels, f.NearSurfacePercent(),
        f.observed_surface, f.ObservedOccupiedPercent(), f.cloud_points, f.cloud_rms,
        100.0 * f.cloud_far / std::max<std::size_t>(1, f.cloud_points), f.cloud_rms_near,
        maps.stats.seconds_total);
  } catch (const std::exception& e) {
    std::cerr << "headway_map_check: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
