// headway import BAG --out SEQ: a ROS 1 bag into the sequence folder the stages read.

#include "headway/pipeline/import.hpp"

#include <cstdio>

#include "commands/commands.hpp"

namespace headway::apps {
namespace {

struct ImportArgs {
  pipeline::ImportRequest request;
  std::string bag, out;
  bool quiet = false;
};

void Run(ImportArgs& a) {
  if (a.bag.empty()) throw CLI::RequiredError("BAG");
  if (a.out.empty()) throw CLI::RequiredError("--out");
  a.request.bag = a.bag;
  a.request.out = a.out;
  const pipeline::ImportReport r = pipeline::Import(a.request);
  if (a.quiet) return;
  std::printf(
      "import: %zu colour (%s), %zu depth (%s, scale %.0f%s), %zu scans, %zu odometry, %zu "
      "ground-truth poses; %.1f MB in %.2f s (%.1f MB/s)\n",
      r.rgb, r.rgb_encoding.c_str(), r.depth, r.depth_encoding.c_str(), r.depth_scale,
      r.depth_lossless ? ", lossless" : "", r.scans, r.odometry, r.groundtruth, r.megabytes,
      r.seconds, r.megabytes / std::max(1e-9, r.seconds));
  if (!r.depth_lossless) {
    std::printf("import: depth rounded to 1/%.0f m: at most %.2g m off\n", r.depth_scale,
                r.depth_max_error);
  }
  if (r.depth_clipped > 0) {
    std::printf("import: %zu depth readings beyond %.1f m written as no reading\n", r.depth_clipped,
                65535.0 / r.depth_scale);
  }
}

}  // namespace

void AddImportCommand(CLI::App& root) {
  auto a = std::make_shared<ImportArgs>();
  pipeline::ImportRequest& r = a->request;
  CLI::App* cmd = root.add_subcommand(
      "import",
      "A ROS 1 bag into a sequence folder: rgb/, depth/, rgb.txt, depth.txt, camera.yaml, and "
      "laser.txt, odom.txt, groundtruth.txt where asked or present");
  cmd->add_option("BAG", a->bag, "ROS 1 bag (TUM's topics by default)");
  cmd->add_option("--out", a->out, "Sequence folder to write (must not exist)");
  cmd->add_option("--rgb", r.rgb, "Colour topic (sensor_msgs/Image or CompressedImage)")
      ->capture_default_str();
  cmd->add_option("--depth", r.depth, "Depth topic (16UC1 millimetres or 32FC1 metres)")
      ->capture_default_str();
  cmd->add_option("--camera-info", r.camera_info, "CameraInfo of the colour camera")
      ->capture_default_str();
  cmd->add_option("--scan", r.scan, "LaserScan topic (default /scan when the bag has it)");
  cmd->add_option("--odom", r.odom, "Odometry topic (default /odom when the bag has it)");
  cmd->add_option("--groundtruth", r.groundtruth,
                  "PARENT:CHILD tf transform for groundtruth.txt (TUM: /world:/kinect)");
  cmd->add_option("--start", r.start, "Seconds from the bag's start")->capture_default_str();
  cmd->add_option("--duration", r.duration, "Seconds to import (0: to the end)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
