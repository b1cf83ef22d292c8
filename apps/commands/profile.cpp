// headway profile WS: cross-sections of the mapped roadway against its design every --every
// metres of chainage: over- and under-break (profiles.csv, profiles_summary.txt), the section
// sheet (profiles.svg) and the cloud coloured by its distance to the design (deviation.ply).

#include <cstdio>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "headway/pipeline/survey.hpp"

namespace headway::apps {
namespace {

struct ProfileArgs {
  std::string workspace, design, out, config;
  survey::ProfileOptions options;
  bool dump_config = false, quiet = false;
};

void Run(const ProfileArgs& a) {
  if (a.dump_config) return DumpOptions(a.options);
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  const pipeline::ProfileReport r = pipeline::Profile({a.workspace, a.design, a.out, a.options});
  if (a.quiet) return;
  const survey::ProfileSummary& s = r.result.summary;
  double over = 0.0, under = 0.0;
  for (const auto& section : r.result.sections) {
    over = std::max(over, section.max_overbreak);
    under = std::max(under, section.max_underbreak);
  }
  std::printf(
      "profile: %zu sections from %zu points against %s; coverage %.0f %%; over-break %.3f m3 "
      "(max %.3f m), under-break %.3f m3 (max %.3f m); %.2f s\n",
      s.sections, s.points, r.design.filename().c_str(), 100.0 * s.mean_coverage,
      s.overbreak_volume, over, s.underbreak_volume, under, s.seconds);
}

}  // namespace

void AddProfileCommand(CLI::App& root) {
  auto a = std::make_shared<ProfileArgs>();
  CLI::App* cmd = root.add_subcommand(
      "profile",
      "Cross-section profiles of the map against the roadway design: over- and under-break "
      "every --every metres of chainage (profiles.csv, profiles_summary.txt, profiles.svg, "
      "deviation.ply)");
  cmd->add_option("WS", a->workspace, "Workspace (after octree: cloud.pcd)");
  cmd->add_option("--design", a->design, "Roadway design (default: the sequence's roadway.yaml)");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section profile; see --dump-config)");
  cmd->add_option("--every", a->options.every, "Metres of chainage between sections")
      ->capture_default_str();
  cmd->add_option("--slice", a->options.slice, "Section thickness, metres (points within ±half)")
      ->capture_default_str();
  cmd->add_option("--tolerance", a->options.tolerance,
                  "Metres of over- or under-break the summary reports runs beyond")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder (default: the workspace)");
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
