// headway octree WS: the dense point cloud (cloud.pcd), the OctoMap (map.bt) and its 2D slice
// (octree_grid.pgm/.yaml) from the depth frames at the workspace's camera poses, and a top view
// (octree_top.png).

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "commands/workspace.hpp"
#include "headway/core/frames.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/cloud_io.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/map_server.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/octree/octree_map.hpp"
#include "headway/render/map_images.hpp"

namespace headway::apps {
namespace fs = std::filesystem;
namespace {

struct OctreeArgs {
  std::string workspace, poses, config, frames = "all";
  std::vector<double> band;
  octree::OctreeOptions options;
  bool ply = false, dump_config = false, quiet = false, progress = false;
};

std::string Summary(const octree::OctreeStats& s, const fs::path& poses, std::size_t repeating) {
  char buf[1024];
  std::snprintf(
      buf, sizeof(buf),
      "poses: %s\nframes: %zu\nframes_repeating: %zu\npoints_inserted: %zu\ncloud_points_raw: %zu\n"
      "cloud_points: %zu\noccupied_leaves: %zu\nfree_leaves: %zu\n"
      "seconds_loading: %.3f\nseconds_octree: %.3f\nseconds_cloud: %.3f\n"
      "seconds_total: %.3f\nframes_per_second: %.2f\n",
      poses.string().c_str(), s.frames, repeating, s.points_inserted, s.cloud_points_raw,
      s.cloud_points, s.occupied_leaves, s.free_leaves, s.seconds_loading, s.seconds_octree,
      s.seconds_cloud, s.seconds_total, s.frames / std::max(1e-9, s.seconds_total));
  return buf;
}

void Run(OctreeArgs& a) {
  if (a.frames == "keyframes") a.options.keyframes_only = true;
  if (!a.band.empty()) a.options.band_min = a.band[0], a.options.band_max = a.band[1];
  if (a.dump_config) return DumpOptions(a.options);
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  octree::Validate(a.options);
  const fs::path ws = a.workspace;
  const io::Manifest manifest = io::ReadManifest(ws);
  const io::Sequence seq = io::ReadWorkspaceSequence(manifest);
  const fs::path poses = a.poses.empty() ? DefaultPosesFile(ws) : fs::path(a.poses);
  if (!fs::exists(poses)) {
    throw io::DataError(poses, "", "missing: run `headway odometry WS` first or give --poses");
  }
  // Idempotent for the workspace's own trajectories; puts a ground truth in another world frame
  // (e.g. groundtruth.txt) into the run's map frame.
  const core::Trajectory T_map_camera = core::CameraTrajectoryInMapFrame(
      io::ReadTumTrajectory(poses), manifest.camera.mounting.T_body_camera);
  if (T_map_camera.empty()) throw io::DataError(poses, "", "no poses");
  std::vector<std::size_t> keyframes;
  if (a.options.keyframes_only) {
    if (!fs::exists(ws / "keyframes.txt")) {
      throw io::DataError(ws / "keyframes.txt", "", "missing: run `headway odometry WS` first");
    }
    for (const auto& k : io::ReadKeyframes(ws / "keyframes.txt")) keyframes.push_back(k.frame);
  }
  std::size_t repeating = 0;  // frames left out as repeating the last one's rays (min_shift)
  const io::SequenceFrames source(seq);
  const auto frames = octree::SelectMapFrames(
      source, T_map_camera, a.options.keyframes_only ? &keyframes : nullptr, a.options, &repeating);
  if (frames.empty()) {
    throw io::DataError(poses, "", "no pose within max_pose_gap of any frame of the sequence");
  }
  ProgressBar bar("octree", "frames", !a.quiet || a.progress);
  const octree::OctreeResult r =
      octree::BuildMaps(source, frames, seq.camera.intrinsics, a.options, bar.Callback());
  bar.Finish();
  const core::OccupancyGrid grid =
      octree::ProjectOctree(*r.tree, a.options.band_min, a.options.band_max);

  io::WritePointCloudPcd(ws / "cloud.pcd", r.cloud);
  std::vector<std::string> outputs{"cloud.pcd",       "map.bt",         "octree_grid.yaml",
                                   "octree_grid.pgm", "octree_top.png", "octree_summary.txt"};
  if (a.ply) {
    io::WritePointCloudPly(ws / "cloud.ply", r.cloud);
    outputs.push_back("cloud.ply");
  }
  io::WriteOctree(ws / "map.bt", *r.tree);
  io::WriteOccupancyMap(ws / "octree_grid.yaml", grid);
  // Top view: the cloud below the band's top (not the roof) over the projected grid.
  render::TopViewOptions view;
  view.z_max = a.options.band_max;
  io::WriteBytesAtomically(ws / "octree_top.png",
                           io::EncodePicture(render::RenderCloudTopView(r.cloud, &grid, view)));
  const std::string summary = Summary(r.stats, poses, repeating);
  io::WriteAtomically(ws / "octree_summary.txt", [&](std::ostream& o) { o << summary; });
  io::RecordStage(ws, "octree", FlattenOptions(a.options), {poses}, outputs);
  if (!a.quiet) {
    std::printf(
        "octree: %zu frames, %zu cloud points, %zu occupied / %zu free leaves, "
        "grid %dx%d; %.2f s (%.1f frames/s)\n",
        r.stats.frames, r.stats.cloud_points, r.stats.occupied_leaves, r.stats.free_leaves,
        grid.width(), grid.height(), r.stats.seconds_total,
        r.stats.frames / std::max(1e-9, r.stats.seconds_total));
  }
}

}  // namespace

void AddOctreeCommand(CLI::App& root) {
  auto a = std::make_shared<OctreeArgs>();
  CLI::App* cmd =
      root.add_subcommand("octree",
                          "Dense point cloud (cloud.pcd), OctoMap octree (map.bt) and its 2D slice "
                          "(octree_grid.pgm/.yaml) from the depth frames at the camera poses");
  cmd->add_option("WS", a->workspace, "Workspace (after odometry, or optimize)");
  cmd->add_option("--poses", a->poses,
                  "Camera poses, TUM (default WS/trajectory.txt, else WS/odometry.txt)");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section octree; see --dump-config)");
  cmd->add_option("--resolution", a->options.resolution, "Octree leaf size, metres")
      ->capture_default_str();
  cmd->add_option("--max-range", a->options.max_range, "Sensor range inserted, metres")
      ->capture_default_str();
  cmd->add_option("--frames", a->frames,
                  "all or keyframes (each less those repeating the last inserted frame's rays: "
                  "octree.min_shift)")
      ->check(CLI::IsMember({"all", "keyframes"}))
      ->capture_default_str();
  cmd->add_option("--band", a->band,
                  "zmin zmax of octree_grid along map Z, metres, relative to the first body pose "
                  "(default 0.2 3.0)")
      ->expected(2);
  cmd->add_flag("--ply", a->ply, "Also write cloud.ply");
  cmd->add_option("--threads", a->options.threads, "Threads for reading frames (0 = all cores)")
      ->capture_default_str();
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &a->progress);
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
