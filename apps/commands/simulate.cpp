// headway simulate: a synthetic roadway sequence (RGB-D, laser, odometry) with exact ground truth.

#include "headway/sim/simulate.hpp"

#include <cstdio>
#include <iostream>

#include "commands/commands.hpp"
#include "commands/progress.hpp"
#include "headway/io/config.hpp"

namespace headway::apps {
namespace {

struct SimulateArgs {
  std::string out, config, preset = "roadway";
  std::uint64_t seed = 0;
  bool seed_given = false;
  int threads = -1;
  bool dump_config = false;
  bool quiet = false, progress = false;
};

void Run(const SimulateArgs& args) {
  sim::SimOptions options = sim::Preset(args.preset);
  if (!args.config.empty()) {
    io::ConfigReader reader(args.config);
    Fields(reader, options);
    reader.Finish();
  }
  if (args.seed_given) options.seed = args.seed;
  if (args.threads >= 0) options.threads = args.threads;
  if (args.dump_config) {
    io::ConfigWriter writer;
    Fields(writer, options);
    std::cout << writer.Text();
    return;
  }
  if (args.out.empty()) throw CLI::RequiredError("--out");
  ProgressBar bar("simulate", "frames", !args.quiet || args.progress);
  const sim::SimulationSummary s = sim::Simulate(options, args.out, bar.Callback());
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
  cmd->add_option("--out", args->out, "Output sequence folder");
  cmd->add_option("--preset", args->preset,
                  "roadway (60 m, thousands of frames), small, dark, junction")
      ->capture_default_str()
      ->check(CLI::IsMember(sim::PresetNames()));
  cmd->add_option("--config", args->config,
                  "YAML options on top of the preset (see --dump-config)");
  cmd->add_option("--seed", args->seed, "Seed of every random choice and noise")
      ->each([args](const std::string&) { args->seed_given = true; });
  cmd->add_option("--threads", args->threads, "Render threads (0: all cores)");
  cmd->add_flag("--dump-config", args->dump_config, "Print the options (preset + config) and exit");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &args->progress);
  cmd->callback([args]() { Run(*args); });
}

}  // namespace headway::apps
