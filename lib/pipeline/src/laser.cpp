#include "headway/pipeline/laser.hpp"

#include <fmt/printf.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "headway/core/frames.hpp"
#include "headway/core/options.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/cloud_io.hpp"
#include "headway/io/error.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/laser_io.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/map_server.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/laser/occupancy.hpp"
#include "headway/laser/odometry_noise.hpp"
#include "headway/pipeline/workspace.hpp"
#include "headway/render/map_images.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

// Where the scans, the camera mounting and the output go.
struct GridInput {
  fs::path laser;  // laser.txt, sequence folder or CARMEN log
  fs::path out;
  std::optional<io::Manifest> manifest;  // when INPUT is a workspace
  std::optional<io::CameraConfig> camera;
  std::optional<fs::path> sequence;
};

GridInput ResolveInput(const GridRequest& a) {
  GridInput in;
  const fs::path input = a.input;
  if (!fs::exists(input)) throw io::DataError(input, "", "does not exist");
  if (fs::is_directory(input) && fs::exists(io::ManifestPath(input))) {
    in.manifest = io::ReadManifest(input);
    in.sequence = in.manifest->sequence;
    in.camera = in.manifest->camera;
    in.laser = in.manifest->sequence / "laser.txt";
    in.out = a.out.empty() ? input : a.out;
  } else {
    if (a.out.empty()) throw std::invalid_argument("an output folder (the input is no workspace)");
    in.laser = input;
    in.out = a.out;
    if (fs::is_directory(input)) {
      in.sequence = input;
      if (fs::exists(input / "camera.yaml")) in.camera = io::ReadCameraYaml(input / "camera.yaml");
    }
  }
  if (!fs::exists(in.laser)) {
    throw io::DataError(in.laser, "", "missing: the input has no laser scans");
  }
  return in;
}

core::Trajectory ToTum(const std::vector<core::LaserScan>& scans,
                       const std::vector<core::Pose2>& poses, const std::vector<bool>& valid) {
  core::Trajectory t;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    if (valid[k]) t.Add(scans[k].stamp, poses[k].ToPose3());
  }
  return t;
}

std::string GridSummary(const std::string& mode, bool renumbered, std::size_t scans,
                        std::size_t mapped, const laser::SlamStats* s, const core::OccupancyGrid& g,
                        double seconds) {
  std::string buf;
  buf = fmt::sprintf(
      "mode: %s\nstamps_renumbered: %s\nscans: %zu\nscans_mapped: %zu\ngrid_width: "
      "%d\ngrid_height: %d\n"
      "resolution: %.3f\nseconds_total: %.3f\nscans_per_second: %.1f\n",
      mode.c_str(), renumbered ? "yes" : "no", scans, mapped, g.width(), g.height(), g.resolution(),
      seconds, scans / std::max(1e-9, seconds));
  std::string text = buf;
  if (s) {
    buf = fmt::sprintf(
        "scans_matched: %zu\nscans_degenerate: %zu\nscans_odometry: %zu\nscans_unmatched: %zu\n"
        "nodes: %zu\nsubmaps: %zu\nloop_searches: %zu\nloop_confirm_searches: %zu\n"
        "loop_candidates: %zu\nloops: %zu\n"
        "loops_rejected: %zu\nloops_gated: %zu\nloops_on_edge: %zu\noptimizations: %zu\n"
        "mean_match_score: %.3f\nseconds_matching: %.3f\nseconds_loops: %.3f\n"
        "seconds_optimizing: %.3f\nrefine_pairs: %zu\nseconds_refining: %.3f\n",
        s->scans_matched, s->scans_degenerate, s->scans_odometry, s->scans_unmatched, s->nodes,
        s->submaps, s->loop_searches, s->loop_confirm_searches, s->loop_candidates, s->loops,
        s->loops_rejected, s->loops_gated, s->loops_on_edge, s->optimizations, s->mean_match_score,
        s->seconds_matching, s->seconds_loops, s->seconds_optimizing, s->refine_pairs,
        s->seconds_refining);
    text += buf;
    text += fmt::sprintf("front_end_fused: %s\n", s->fused ? "yes" : "no");
    text += fmt::sprintf("match_nodes_only: %s\n", s->matched_nodes_only ? "yes" : "no");
    if (s->odometry_nodes != static_cast<std::size_t>(-1)) {
      text += fmt::sprintf("odometry_nodes: %zu\n", s->odometry_nodes);
    }
    // Metres: the mean linear branch-and-bound window of the loop searches.
    text += fmt::sprintf(
        "loop_window_mean: %.3f\n",
        s->loop_window_sum / static_cast<double>(std::max<std::size_t>(1, s->loop_searches)));
    if (s->odometry_heading_bias != 0.0) {
      text += fmt::sprintf("front_end_heading_bias_per_metre: %.6f\n", s->odometry_heading_bias);
    }
    if (s->scans_degenerate_geometry != static_cast<std::size_t>(-1)) {
      text += fmt::sprintf("scans_degenerate_by_geometry: %zu\n", s->scans_degenerate_geometry);
    }
    if (s->odometry_calibrated) {
      text += fmt::sprintf(
          "odometry_scale: %.5f\nodometry_heading_per_metre: %.6f\nodometry_noise_share: %.3f\n",
          s->odometry_scale, s->odometry_heading_per_metre, s->odometry_noise_share);
    }
  }
  return text;
}

}  // namespace

GridReport Grid(const GridRequest& a, const core::ProgressFn& progress) {
  core::RequireValid(a.options.occupancy);
  core::RequireValid(a.options.slam);
  const auto t0 = std::chrono::steady_clock::now();
  const GridInput in = ResolveInput(a);
  const io::LaserLog log = io::ReadLaserInput(in.laser);
  if (log.scans.empty()) throw io::DataError(in.laser, "", "holds no laser scans");
  GridReport report;
  if (log.renumbered) report.note = log.note;
  const auto& scans = log.scans;
  const std::size_t n = scans.size();
  const core::Pose3 T_body_laser =
      in.camera ? in.camera->mounting.T_body_laser : core::DefaultBodyLaser();

  // Which poses: the camera's, the log's, or laser SLAM.
  fs::path camera_poses = a.poses;
  if (camera_poses.empty() && in.manifest && !a.slam && !a.log_poses) {
    const fs::path p = DefaultPosesFile(a.input);
    if (fs::exists(p)) camera_poses = p;
  }
  std::vector<core::Pose2> poses(n);
  std::vector<bool> valid(n, false);
  std::vector<laser::ScanInMap> projected;
  std::string& mode = report.mode;
  std::optional<laser::SlamResult> slam;
  std::vector<std::string> outputs{"grid.yaml", "grid.pgm", "grid_summary.txt"};
  std::vector<fs::path> inputs{in.laser};

  if (!camera_poses.empty()) {
    if (!in.camera) {
      throw io::DataError(in.laser, "", "camera poses need the sequence's camera.yaml mounting");
    }
    mode = "camera poses";
    inputs.push_back(camera_poses);
    const core::Trajectory T_map_camera = core::CameraTrajectoryInMapFrame(
        io::ReadTumTrajectory(camera_poses), in.camera->mounting.T_body_camera);
    const core::Pose3 T_camera_laser = in.camera->mounting.T_body_camera.Inverse() * T_body_laser;
    for (std::size_t k = 0; k < n; ++k) {
      const auto T = T_map_camera.At(scans[k].stamp, a.options.max_pose_gap);
      if (!T) continue;
      const core::Pose3 T_map_laser = *T * T_camera_laser;
      projected.push_back(laser::ProjectScan(scans[k], T_map_laser, a.options.occupancy.max_range,
                                             a.options.occupancy.no_return_range));
      poses[k] = core::Pose2::FromPose3(T_map_laser);
      valid[k] = true;
    }
    if (projected.empty()) {
      throw io::DataError(camera_poses, "", "no camera pose within max_pose_gap of any scan");
    }
  } else if (a.log_poses) {
    mode = "log poses";
    for (std::size_t k = 0; k < n; ++k) {
      if (!scans[k].pose) continue;
      poses[k] = *scans[k].pose;
      valid[k] = true;
      projected.push_back(laser::ProjectScan(scans[k], poses[k], a.options.occupancy.max_range,
                                             a.options.occupancy.no_return_range));
    }
    if (projected.empty()) throw io::DataError(in.laser, "", "--log-poses: the log has no poses");
  } else {
    // Odometry prior: a file, the sequence's odom.txt, the log's own fields, or noisy reference.
    std::optional<std::vector<core::Pose2>> odometry;
    fs::path odom_file = a.odom;
    if (odom_file.empty() && in.sequence && fs::exists(*in.sequence / "odom.txt")) {
      odom_file = *in.sequence / "odom.txt";
    }
    if (a.noisy_odometry) {
      std::vector<core::Pose2> reference;
      for (const auto& s : scans) {
        if (!s.pose) throw io::DataError(in.laser, "", "--noisy-odometry: a scan has no pose");
        reference.push_back(*s.pose);
      }
      odometry = laser::NoisyOdometry(reference, a.options.noise);
      mode = "laser SLAM, odometry from the log's poses with seeded noise";
    } else if (!a.no_odometry && !odom_file.empty()) {
      inputs.push_back(odom_file);
      const core::Trajectory odom = io::ReadTumTrajectory(odom_file);
      odometry.emplace();
      for (const auto& s : scans) {
        const auto T = odom.At(s.stamp, a.options.max_pose_gap);
        if (!T) {
          throw io::DataError(
              odom_file, "",
              "no odometry within max_pose_gap of scan stamp " + std::to_string(s.stamp));
        }
        odometry->push_back(core::Pose2::FromPose3(*T * T_body_laser));
      }
      mode = "laser SLAM, odometry " + odom_file.filename().string();
    } else if (!a.no_odometry && std::all_of(scans.begin(), scans.end(), [](const auto& s) {
                 return s.odometry.has_value();
               })) {
      odometry.emplace();
      for (const auto& s : scans) odometry->push_back(*s.odometry);
      mode = "laser SLAM, the log's odometry";
    } else {
      mode = "laser SLAM, no odometry";
    }
    slam = laser::RunLaserSlam(scans, odometry ? &*odometry : nullptr, a.options.slam, progress);
    // Map frame: the log's frame at the first scan when it has poses, the body frame at the
    // first frame for a sequence, else the first scan's laser frame.
    core::Pose2 T_map_first;
    if (scans.front().pose) {
      T_map_first = *scans.front().pose;
    } else if (in.sequence) {
      T_map_first = core::Pose2::FromPose3(T_body_laser);
    }
    // Matched only at its nodes, the map holds only them (SlamOptions::match_nodes_only).
    const bool nodes_only = slam->stats.matched_nodes_only;
    for (std::size_t k = 0; k < n; ++k) {
      poses[k] = T_map_first * slam->poses[k];
      valid[k] = true;
      if (nodes_only && slam->graph.vertices.count(static_cast<int>(k)) == 0) continue;
      projected.push_back(laser::ProjectScan(scans[k], poses[k], a.options.occupancy.max_range,
                                             a.options.occupancy.no_return_range));
    }
    for (auto& [id, v] : slam->graph.vertices) v = T_map_first * v;
  }

  // The body origin's path, where the machine itself stood.
  std::vector<Eigen::Vector2d> body_path;
  const core::Pose3 T_laser_body = T_body_laser.Inverse();
  for (std::size_t k = 0; k < n; ++k) {
    if (valid[k]) body_path.push_back((poses[k].ToPose3() * T_laser_body).translation().head<2>());
  }
  const core::OccupancyGrid grid =
      laser::BuildOccupancyGrid(projected, a.options.occupancy, body_path);
  // The output folder only once there is something to write: a failed run leaves nothing.
  fs::create_directories(in.out);
  io::WriteOccupancyMap(in.out / "grid.yaml", grid);
  if (slam) {
    io::WriteTumTrajectory(in.out / "laser_trajectory.txt", ToTum(scans, poses, valid));
    io::WritePoseGraph2(in.out / "laser_graph.g2o", slam->graph);
    outputs.push_back("laser_trajectory.txt");
    outputs.push_back("laser_graph.g2o");
  }
  if (std::any_of(scans.begin(), scans.end(), [](const auto& s) { return s.pose.has_value(); })) {
    std::vector<core::Pose2> own(n);
    std::vector<bool> has(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (scans[k].pose) own[k] = *scans[k].pose, has[k] = true;
    }
    io::WriteTumTrajectory(in.out / "log_poses.txt", ToTum(scans, own, has));
    outputs.push_back("log_poses.txt");
  }
  if (!camera_poses.empty() && fs::exists(in.out / "cloud.pcd")) {
    const io::ColorCloud cloud = io::ReadPointCloudPcd(in.out / "cloud.pcd");
    render::TopViewOptions view;
    view.z_max = a.options.composite_z_max;
    view.pixel = grid.resolution();
    io::WriteBytesAtomically(in.out / "composite.png",
                             io::EncodePicture(render::RenderCloudTopView(cloud, &grid, view)));
    outputs.push_back("composite.png");
    inputs.push_back(in.out / "cloud.pcd");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.seconds = seconds;
  const std::string summary = GridSummary(mode, log.renumbered, n, projected.size(),
                                          slam ? &slam->stats : nullptr, grid, seconds);
  io::WriteAtomically(in.out / "grid_summary.txt", [&](std::ostream& o) { o << summary; });
  if (in.manifest && fs::equivalent(in.out, a.input)) {
    io::RecordStage(in.out, "grid", FlattenOptions(a.options), inputs, outputs);
  }
  report.scans = n;
  report.grid = grid;
  if (slam) report.slam = slam->stats;
  return report;
}

}  // namespace headway::pipeline
