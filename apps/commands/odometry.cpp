// headway odometry WS: camera trajectory from features, matches and depth; keyframes and graph.

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/pipeline/frontend.hpp"

namespace headway::apps {
namespace {

struct OdometryArgs {
  std::string workspace, config;
  odometry::OdometryOptions options;
  bool no_icp = false, dump_config = false, quiet = false, progress = false;
};

void Run(OdometryArgs& a) {
  if (a.no_icp) a.options.icp.enabled = false;
  if (a.dump_config) return DumpOptions(a.options);
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  ProgressBar bar("odometry", "frames", !a.quiet || a.progress);
  const pipeline::OdometryReport report =
      pipeline::Odometry(a.workspace, a.options, bar.Callback());
  bar.Finish();
  const odometry::OdometryResult& r = report.result;
  if (!a.quiet) {
    std::printf("odometry: %zu frames, %zu keyframes, %zu lost; %.2f s, %.1f frames/s\n",
                r.trajectory.size(), r.keyframes.size(), r.lost_frames, r.times.total,
                r.trajectory.size() / std::max(1e-9, r.times.total));
    for (std::size_t k = 1; k < r.status.size(); ++k) {
      if (r.status[k].lost) std::printf("odometry: frame %zu lost (constant-velocity guess)\n", k);
    }
  }
}

}  // namespace

void AddOdometryCommand(CLI::App& root) {
  auto a = std::make_shared<OdometryArgs>();
  CLI::App* cmd = root.add_subcommand(
      "odometry",
      "RGB-D odometry: RANSAC + SVD on feature matches, point-to-plane ICP on depth; "
      "keyframes by the motion index; writes odometry.txt, keyframes.txt, graph.g2o");
  cmd->add_option("WS", a->workspace, "Workspace with features.hwf and matches.hwm");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section odometry; see --dump-config)");
  cmd->add_option("--keyframe-threshold", a->options.keyframes.threshold,
                  "Motion index (w_t |t| + w_r angle) that makes a keyframe")
      ->capture_default_str();
  cmd->add_flag("--no-icp", a->no_icp, "Features only (RANSAC + SVD), no ICP refinement");
  cmd->add_option("--seed", a->options.seed, "RANSAC seed")
      ->check(NonNegative())
      ->capture_default_str();
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &a->progress);
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
