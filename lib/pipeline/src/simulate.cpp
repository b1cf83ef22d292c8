#include "headway/pipeline/simulate.hpp"

#include <fmt/printf.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "headway/core/options.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/config.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/laser_io.hpp"
#include "headway/io/roadway_io.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/sim/simulate.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

// Removes the temporary output folder unless it was moved into place.
class TempFolder {
 public:
  explicit TempFolder(const fs::path& target)
      : path_(target.parent_path() /
              ("." + target.filename().string() + ".partial." + std::to_string(::getpid()))) {
    // A simulate killed by a signal leaves its folder: removed once its process is gone.
    io::RemoveStaleFolders(target.parent_path(), "." + target.filename().string() + ".partial.");
    fs::remove_all(path_);
    fs::create_directories(path_ / "rgb");
    fs::create_directories(path_ / "depth");
  }
  ~TempFolder() {
    if (!moved_) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  const fs::path& path() const { return path_; }
  void MoveTo(const fs::path& target) {
    if (fs::exists(target)) fs::remove_all(target);
    fs::rename(path_, target);
    moved_ = true;
  }

 private:
  fs::path path_;
  bool moved_ = false;
};

void CheckTarget(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) {
    throw std::runtime_error(out.string() + ": exists and is not a folder");
  }
  if (fs::is_empty(out, ec) || fs::exists(out / "sim.yaml")) return;
  throw std::runtime_error(out.string() +
                           ": exists and is not a simulate output (no sim.yaml); not replacing it");
}

std::string StampName(double stamp) {
  std::string buf;
  buf = fmt::sprintf("%.6f.png", stamp);
  return buf;
}

}  // namespace

SimulationSummary Simulate(const sim::SimOptions& options, const fs::path& out_in,
                           const core::ProgressFn& progress) {
  core::RequireValid(options);
  const fs::path out = fs::absolute(out_in).lexically_normal();
  CheckTarget(out);
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());

  const sim::Recording r = sim::PlanRecording(options);
  TempFolder temp(out);
  const fs::path dir = temp.path();

  std::vector<std::pair<double, std::string>> rgb_list, depth_list;
  std::vector<io::BodyPoseRow> truth;
  for (std::size_t k = 0; k < r.stamps.size(); ++k) {
    rgb_list.emplace_back(r.stamps[k], "rgb/" + StampName(r.stamps[k]));
    depth_list.emplace_back(r.stamps[k], "depth/" + StampName(r.stamps[k]));
    truth.push_back(io::ToBodyPoseRow(r.stamps[k], r.body_poses[k]));
  }
  io::WriteImageList(dir / "rgb.txt", rgb_list);
  io::WriteImageList(dir / "depth.txt", depth_list);
  io::WriteTumTrajectory(dir / "groundtruth.txt", r.groundtruth);
  io::WriteTumTrajectory(dir / "body_groundtruth.txt", r.body_groundtruth);
  io::WriteTumTrajectory(dir / "odom.txt", r.odometry);
  io::WriteBodyPoseCsv(dir / "body_pose_truth.csv", truth);
  io::WriteCameraYaml(dir / "camera.yaml", r.camera);
  io::WriteLaserTxt(dir / "laser.txt", r.scans);
  io::WriteRoadwayYaml(dir / "roadway.yaml", r.design);
  io::WriteObstacles(dir / "obstacles.yaml", r.obstacles);
  {
    io::ConfigWriter writer;
    sim::SimOptions copy = options;
    Fields(writer, copy);
    const std::string text = writer.Text();
    io::WriteAtomically(dir / "sim.yaml", [&](std::ostream& o) { o << text; });
  }

  // Huffman-only for colour and run-length for depth: as small as deflate level 1, faster.
  const sim::RenderSummary rendered = sim::RenderFrames(
      options, r,
      [&](std::size_t k, const cv::Mat& colour, const cv::Mat& depth) {
        const std::string name = StampName(r.stamps[k]);
        io::WriteBytesAtomically(dir / "rgb" / name,
                                 io::EncodePng(colour, 1, io::PngStrategy::kHuffmanOnly));
        io::WriteBytesAtomically(dir / "depth" / name,
                                 io::EncodePng(depth, 1, io::PngStrategy::kRle));
      },
      progress);

  temp.MoveTo(out);
  SimulationSummary summary;
  summary.frames = r.stamps.size();
  summary.scans = r.scans.size();
  summary.duration = r.duration;
  summary.path_length = r.path_length;
  summary.triangles = rendered.triangles;
  summary.render_seconds = rendered.seconds;
  summary.frames_per_second =
      rendered.seconds > 0 ? static_cast<double>(summary.frames) / rendered.seconds : 0.0;
  summary.threads = rendered.threads;
  return summary;
}

}  // namespace headway::pipeline
