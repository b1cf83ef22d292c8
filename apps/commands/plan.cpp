// headway plan COSTMAP.yaml --start x,y,yaw --goal x,y,yaw --out WS: the global path (Dijkstra
// or A*) and a timed-elastic-band local plan driven through a simulation in which obstacles
// appear; path.txt, local_path.txt, plan.png.

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/footprint.hpp"
#include "commands/options_file.hpp"
#include "headway/io/manifest.hpp"
#include "headway/pipeline/navigation.hpp"

namespace headway::apps {
namespace fs = std::filesystem;
namespace {

using pipeline::PlanOptions;

struct PlanArgs {
  std::string costmap, out, start, goal, obstacles, footprint, config;
  PlanOptions options;
  bool dump_config = false, quiet = false;
};

void Run(PlanArgs& a) {
  if (a.dump_config) return DumpOptions(a.options);
  if (a.costmap.empty()) throw CLI::RequiredError("COSTMAP.yaml");
  if (a.out.empty()) throw CLI::RequiredError("--out");
  pipeline::PlanRequest request{a.costmap, a.out, {}, {}, a.obstacles, {}, a.options};
  if (a.start.empty() || a.goal.empty()) {
    if (!fs::exists(io::ManifestPath(a.out))) {
      throw CLI::RequiredError("--start and --goal (--out is not a workspace)");
    }
  }
  if (!a.start.empty()) request.start = ParsePose("--start", a.start);
  if (!a.goal.empty()) request.goal = ParsePose("--goal", a.goal);
  if (!a.footprint.empty()) request.footprint = ParseFootprint(a.footprint);
  const pipeline::PlanReport r = pipeline::Plan(request);
  const navigation::LocalRun& local = r.local;
  if (!a.quiet) {
    std::printf("plan: %s path %.1f m (cost %.0f, %zu cells expanded, %.3f s)",
                a.options.global.astar ? "A*" : "Dijkstra", r.length, r.cells.cost,
                r.cells.expanded, r.global_seconds);
    if (a.options.run_local) {
      if (local.reached) {
        std::printf("; local plan reached the goal in %.1f s", local.steps.back().t);
      } else {
        std::printf("; local plan blocked at %.1f s at (%.2f, %.2f)", local.blocked_time,
                    local.blocked_pose.x(), local.blocked_pose.y());
      }
    }
    std::printf("\n");
  }
}

}  // namespace

void AddPlanCommand(CLI::App& root) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = root.add_subcommand(
      "plan",
      "Global path (Dijkstra or A*) on a cost map and a timed-elastic-band local plan through "
      "appearing obstacles; writes path.txt, local_path.txt, plan.png");
  cmd->add_option("COSTMAP.yaml", a->costmap, "Raw cost map (costmap.yaml)");
  cmd->add_option("--out", a->out,
                  "Output folder (in a workspace: start/goal default to its "
                  "first and last keyframe, obstacles to its sequence's)");
  cmd->add_option("--start", a->start, "x,y,yaw: metres, radians (body yaw, 0 = heading +Y)");
  cmd->add_option("--goal", a->goal, "x,y,yaw");
  cmd->add_option("--obstacles", a->obstacles, "obstacles.yaml: appear and move during the run");
  cmd->add_option("--footprint", a->footprint, "Body-frame polygon x1,y1;x2,y2;...");
  cmd->add_flag("--astar", a->options.global.astar, "A* instead of Dijkstra (same optimal cost)");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section plan; see --dump-config)");
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
