// headway grid INPUT --out WS: a 2D occupancy grid from laser scans, at known poses (camera
// trajectory or the log's own) or by laser SLAM; the composite laser + vision map.

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/io/manifest.hpp"
#include "headway/pipeline/laser.hpp"

namespace headway::apps {
namespace fs = std::filesystem;
namespace {

struct GridArgs {
  std::string input, out, poses, odom, config;
  laser::GridOptions options;
  bool log_poses = false, slam = false, no_odometry = false, dump_config = false, quiet = false,
       progress = false;
  std::int64_t noisy_seed = -1;
};

void Run(GridArgs& a) {
  if (a.noisy_seed >= 0) a.options.noise.seed = static_cast<std::uint64_t>(a.noisy_seed);
  if (a.dump_config) return DumpOptions(a.options);
  if (a.input.empty()) throw CLI::RequiredError("INPUT");
  const bool workspace = fs::is_directory(a.input) && fs::exists(io::ManifestPath(a.input));
  if (!workspace && a.out.empty()) throw CLI::RequiredError("--out (INPUT is not a workspace)");
  ProgressBar bar("grid: laser SLAM", "scans", !a.quiet || a.progress);
  const pipeline::GridReport r =
      pipeline::Grid({a.input, a.out, a.poses, a.odom, a.log_poses, a.slam, a.no_odometry,
                      a.noisy_seed >= 0, a.options},
                     bar.Callback());
  bar.Finish();
  const std::string& mode = r.mode;
  const std::size_t n = r.scans;
  const core::OccupancyGrid& grid = r.grid;
  const double seconds = r.seconds;
  if (!a.quiet && !r.note.empty()) std::printf("grid: %s\n", r.note.c_str());
  if (!a.quiet) {
    std::printf("grid: %s; %zu scans, grid %dx%d at %g m", mode.c_str(), n, grid.width(),
                grid.height(), grid.resolution());
    if (r.slam) std::printf(", %zu loops, %zu submaps", r.slam->loops, r.slam->submaps);
    std::printf("; %.2f s (%.0f scans/s)\n", seconds, n / std::max(1e-9, seconds));
  }
}

}  // namespace

void AddGridCommand(CLI::App& root) {
  auto a = std::make_shared<GridArgs>();
  CLI::App* cmd = root.add_subcommand(
      "grid",
      "2D occupancy grid from laser scans at known poses or by laser SLAM; writes grid.pgm/.yaml "
      "(map_server), laser_trajectory.txt, composite.png");
  cmd->add_option("INPUT", a->input,
                  "Workspace, sequence folder with laser.txt, laser.txt, or CARMEN log (.gz)");
  cmd->add_option("--out", a->out, "Output folder (default: INPUT when it is a workspace)");
  cmd->add_option("--poses", a->poses,
                  "Camera poses, TUM (with the sequence's mounting); default for a workspace: "
                  "WS/trajectory.txt, else WS/odometry.txt");
  cmd->add_flag("--log-poses", a->log_poses, "Map with the CARMEN log's own poses");
  cmd->add_flag("--slam", a->slam, "Laser SLAM even when camera poses exist");
  cmd->add_option("--odom", a->odom, "Odometry prior for SLAM, TUM T_odom_body");
  cmd->add_option("--noisy-odometry", a->noisy_seed,
                  "SLAM benchmark: odometry made from the log's poses with seeded errors "
                  "(section grid.odometry_noise)")
      ->check(NonNegative());
  cmd->add_flag("--no-odometry", a->no_odometry, "SLAM without an odometry prior");
  cmd->add_option("--resolution", a->options.occupancy.resolution, "Grid cell, metres")
      ->capture_default_str();
  AddConfigOption(cmd, a->config, a->options, "YAML options (section grid; see --dump-config)");
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &a->progress);
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
