// headway octree WS: the dense point cloud (cloud.pcd), the OctoMap (map.bt) and its 2D slice
// (octree_grid.pgm/.yaml) from the depth frames at the workspace's camera poses, and a top view
// (octree_top.png).

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/pipeline/maps.hpp"

namespace headway::apps {
namespace {

struct OctreeArgs {
  std::string workspace, poses, config, frames = "all";
  std::vector<double> band;
  octree::OctreeOptions options;
  bool ply = false, dump_config = false, quiet = false, progress = false;
};

void Run(OctreeArgs& a) {
  if (a.frames == "keyframes") a.options.keyframes_only = true;
  if (!a.band.empty()) a.options.band_min = a.band[0], a.options.band_max = a.band[1];
  if (a.dump_config) return DumpOptions(a.options);
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  ProgressBar bar("octree", "frames", !a.quiet || a.progress);
  const pipeline::OctreeReport r =
      pipeline::Octree({a.workspace, a.poses, a.ply, a.options}, bar.Callback());
  bar.Finish();
  if (!a.quiet) {
    std::printf(
        "octree: %zu frames, %zu cloud points, %zu occupied / %zu free leaves, "
        "grid %dx%d; %.2f s (%.1f frames/s)\n",
        r.stats.frames, r.stats.cloud_points, r.stats.occupied_leaves, r.stats.free_leaves,
        r.grid_width, r.grid_height, r.stats.seconds_total,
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
