// headway simulate: a synthetic roadway sequence (RGB-D, laser, odometry) with exact ground truth,
// or laser scans ray-cast in a map along a trajectory (a CARMEN log with exact truth).

#include "headway/pipeline/simulate.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/io/error.hpp"
#include "headway/io/laser_io.hpp"
#include "headway/io/map_server.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/sim/floor_plan.hpp"
#include "headway/sim/map_laser.hpp"
#include "headway/sim/simulate.hpp"

namespace headway::apps {
namespace {

struct SimulateArgs {
  std::string out, config, preset = "roadway";
  std::string laser_map, poses, floor_plan;
  std::uint64_t seed = 0;
  bool seed_given = false;
  int threads = -1;
  bool dump_config = false;
  bool quiet = false, progress = false;
};

// --laser-map: scans in a map_server map at the poses of a trajectory, written as a CARMEN log.
void RunInMap(const SimulateArgs& args) {
  sim::MapLaserOptions options;
  LoadOptions(args.config, options);
  if (args.seed_given) options.seed = args.seed;
  if (args.dump_config) return DumpOptions(options);
  if (args.poses.empty()) throw CLI::RequiredError("--poses");
  if (args.out.empty()) throw CLI::RequiredError("--out");
  const core::OccupancyGrid map = io::ReadOccupancyMap(args.laser_map);
  const core::Trajectory poses = io::ReadTumTrajectory(args.poses);
  if (poses.empty()) throw io::DataError(args.poses, "", "no poses");
  const std::vector<core::LaserScan> scans = sim::SimulateScansInMap(map, poses, options);
  io::WriteCarmenLog(args.out, scans);
  if (!args.quiet) {
    std::printf(
        "simulate: %zu laser scans of %d beams in %s (%dx%d cells at %g m), %.1f m driven\n"
        "simulate: wrote %s\n",
        scans.size(), options.beams, args.laser_map.c_str(), map.width(), map.height(),
        map.resolution(), poses.Length(), args.out.c_str());
  }
}

// Options of --floor-plan: the plan and the laser that scans it.
struct FloorPlanRun {
  sim::FloorPlanOptions plan;
  sim::MapLaserOptions laser;
};
template <typename Io>
void Fields(Io& io, FloorPlanRun& o) {
  Fields(io, o.plan);
  Fields(io, o.laser);
}

// --floor-plan: a corridor, ring or branches map, a path through it and the scans along it.
void RunFloorPlan(const SimulateArgs& args) {
  FloorPlanRun options;
  options.plan = sim::FloorPlanPreset(args.floor_plan);
  LoadOptions(args.config, options);
  options.plan.layout = args.floor_plan;  // the flag over the file
  if (args.seed_given) options.plan.seed = options.laser.seed = args.seed;
  if (args.dump_config) return DumpOptions(options);
  if (args.out.empty()) throw CLI::RequiredError("--out");
  std::string why;
  if (!options.plan.IsValid(&why)) throw io::DataError(args.config, "", why);
  const sim::FloorPlan plan = sim::MakeFloorPlan(options.plan);
  const std::vector<core::LaserScan> scans =
      sim::SimulateScansInMap(plan.map, plan.path, options.laser);
  const std::filesystem::path out = args.out;
  std::filesystem::create_directories(out);
  io::WriteOccupancyMap(out / "map.yaml", plan.map);
  io::WriteTumTrajectory(out / "truth.txt", plan.path);
  io::WriteCarmenLog(out / "laser.log", scans);
  if (!args.quiet) {
    std::printf(
        "simulate: %s floor plan, %dx%d cells at %g m; %zu laser scans along %.1f m\n"
        "simulate: wrote %s/{map.yaml,map.pgm,truth.txt,laser.log}\n",
        options.plan.layout.c_str(), plan.map.width(), plan.map.height(), plan.map.resolution(),
        scans.size(), plan.path.Length(), args.out.c_str());
  }
}

void Run(const SimulateArgs& args) {
  if (!args.laser_map.empty()) return RunInMap(args);
  if (!args.floor_plan.empty()) return RunFloorPlan(args);
  sim::SimOptions options = sim::Preset(args.preset);
  LoadOptions(args.config, options);
  if (args.seed_given) options.seed = args.seed;
  if (args.threads >= 0) options.threads = args.threads;
  if (args.dump_config) return DumpOptions(options);
  if (args.out.empty()) throw CLI::RequiredError("--out");
  ProgressBar bar("simulate", "frames", !args.quiet || args.progress);
  const pipeline::SimulationSummary s = pipeline::Simulate(options, args.out, bar.Callback());
  bar.Finish();
  if (!args.quiet) {
    std::printf(
        "simulate: %zu RGB-D frames, %zu laser scans, %.1f s, %.1f m driven, %zu triangles\n"
        "simulate: rendered in %.1f s: %.1f frames/s on %d threads\nsimulate: wrote %s\n",
        s.frames, s.scans, s.duration, s.path_length, s.triangles, s.render_seconds,
        s.frames_per_second, s.threads, args.out.c_str());
  }
}

}  // namespace

void AddSimulateCommand(CLI::App& root) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = root.add_subcommand(
      "simulate",
      "Render a synthetic roadway driven by a roadheader: RGB-D frames (TUM layout), laser scans, "
      "track odometry, the roadway design and exact ground truth");
  cmd->add_option("--out", args->out,
                  "Output sequence folder (with --laser-map: the CARMEN log to write)");
  CLI::Option* preset =
      cmd->add_option("--preset", args->preset,
                      "roadway (60 m, thousands of frames), small, dark, junction")
          ->capture_default_str()
          ->check(CLI::IsMember(sim::PresetNames()));
  CLI::Option* laser_map =
      cmd->add_option("--laser-map", args->laser_map,
                      "Instead of a roadway: ray-cast laser scans in this map_server map (YAML) at "
                      "the poses of --poses, and write them as a CARMEN log whose pose fields hold "
                      "the exact truth")
          ->check(CLI::ExistingFile)
          ->excludes(preset);
  CLI::Option* floor_plan =
      cmd->add_option(
             "--floor-plan", args->floor_plan,
             "Instead of a roadway: a floor plan (corridor, ring, branches; section "
             "floor_plan), a path through it and laser scans along it (section map_laser); "
             "--out DIR gets map.yaml/.pgm, truth.txt and laser.log (CARMEN, exact truth)")
          ->check(CLI::IsMember(sim::FloorPlanLayouts()))
          ->excludes(preset)
          ->excludes(laser_map);
  cmd->add_option("--poses", args->poses,
                  "With --laser-map: TUM trajectory of the laser in the map's frame")
      ->needs(laser_map);
  cmd->add_option("--config", args->config,
                  "YAML options on top of the preset (see --dump-config; with --laser-map, "
                  "section map_laser)");
  cmd->add_option("--seed", args->seed, "Seed of every random choice and noise")
      ->check(NonNegative())
      ->each([args](const std::string&) { args->seed_given = true; });
  cmd->add_option("--threads", args->threads, "Render threads (0: all cores)")
      ->excludes(laser_map)
      ->excludes(floor_plan);
  cmd->add_flag("--dump-config", args->dump_config, "Print the options (preset + config) and exit");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &args->progress);
  cmd->callback([args]() { Run(*args); });
}

}  // namespace headway::apps
