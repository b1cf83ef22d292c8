// headway extract SEQ --out WS: ORB features of every frame, lifted to 3D.

#include "headway/features/extract.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/pipeline/frontend.hpp"

namespace headway::apps {
namespace {

struct ExtractArgs {
  std::string sequence, out, config;
  features::ExtractOptions options;
  bool dump_config = false, quiet = false, progress = false;
};

void Run(ExtractArgs& a) {
  if (a.dump_config) return DumpOptions(a.options);
  if (a.sequence.empty()) throw CLI::RequiredError("SEQ");
  if (a.out.empty()) throw CLI::RequiredError("--out");
  ProgressBar bar("extract", "frames", !a.quiet || a.progress);
  const pipeline::ExtractReport report =
      pipeline::Extract(a.sequence, a.out, a.options, bar.Callback());
  bar.Finish();
  if (a.quiet) return;
  if (!report.color_focal_summary.empty()) {
    std::printf("extract: %s\n", report.color_focal_summary.c_str());
  }
  const features::ExtractResult& r = report.result;
  std::printf(
      "extract: %zu frames, %.0f keypoints a frame, %.1f %% with depth; camera from %s\n"
      "extract: %.2f s, %.1f frames/s on %d threads\n",
      r.frames.size(), static_cast<double>(r.keypoints) / std::max<std::size_t>(1, r.frames.size()),
      100.0 * r.with_depth / std::max<std::size_t>(1, r.keypoints), report.camera_source.c_str(),
      r.seconds, r.frames.size() / std::max(1e-9, r.seconds), r.threads);
}

}  // namespace

void AddExtractCommand(CLI::App& root) {
  auto a = std::make_shared<ExtractArgs>();
  CLI::App* cmd = root.add_subcommand(
      "extract",
      "ORB features of every frame of a sequence (TUM layout), bucketed over the image, "
      "undistorted and lifted to 3D with the depth image; starts a workspace");
  cmd->add_option("SEQ", a->sequence, "Sequence folder (rgb.txt, depth.txt, ...)");
  cmd->add_option("--out", a->out, "Workspace folder to create or update");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section extract; see --dump-config)");
  cmd->add_option("--features", a->options.features, "Keypoints per frame")->capture_default_str();
  cmd->add_option("--levels", a->options.levels, "Pyramid levels")->capture_default_str();
  cmd->add_option("--scale", a->options.scale, "Pyramid scale factor")->capture_default_str();
  cmd->add_option("--fast-threshold", a->options.fast_threshold, "FAST threshold")
      ->capture_default_str();
  cmd->add_option("--grid", a->options.grid_cols, "Bucketing grid columns (rows = 3/4 of it)")
      ->each([a](const std::string&) {
        a->options.grid_rows = std::max(1, a->options.grid_cols * 3 / 4);
      });
  cmd->add_option("--threads", a->options.threads, "Worker threads (0: all cores)");
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &a->progress);
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
