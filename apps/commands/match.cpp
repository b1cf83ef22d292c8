// headway match WS: Hamming matches of each frame with the frames before it.

#include "headway/features/match.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/pipeline/frontend.hpp"

namespace headway::apps {
namespace {

struct MatchArgs {
  std::string workspace, config;
  features::MatchOptions options;
  bool dump_config = false, quiet = false, progress = false;
};

void Run(MatchArgs& a) {
  if (a.dump_config) return DumpOptions(a.options);
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  ProgressBar bar("match", "pairs", !a.quiet || a.progress);
  const pipeline::MatchReport r = pipeline::Match(a.workspace, a.options, bar.Callback());
  bar.Finish();
  if (!a.quiet) {
    std::printf("match: %zu frame pairs (window %d), %.0f matches a pair; %.2f s, %.1f frames/s\n",
                r.pairs, a.options.window,
                static_cast<double>(r.matches) / std::max<std::size_t>(1, r.pairs), r.seconds,
                r.frames / std::max(1e-9, r.seconds));
  }
}

}  // namespace

void AddMatchCommand(CLI::App& root) {
  auto a = std::make_shared<MatchArgs>();
  CLI::App* cmd = root.add_subcommand(
      "match",
      "Brute-force Hamming matching of each frame with the previous one(s): mutual best, "
      "distance < max(2 x the pair's minimum, a floor), optional ratio test");
  cmd->add_option("WS", a->workspace, "Workspace made by extract");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section match; see --dump-config)");
  cmd->add_option("--window", a->options.window, "Match with this many previous frames")
      ->capture_default_str();
  cmd->add_option("--floor", a->options.distance_floor, "Distance floor of the filter, bits")
      ->capture_default_str();
  cmd->add_option("--ratio", a->options.ratio, "Ratio test (0: off)")->capture_default_str();
  cmd->add_option("--threads", a->options.threads, "Worker threads (0: all cores)");
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &a->progress);
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
