// headway loopclose WS: loop closures between keyframes; `--train OUT WS...` builds a vocabulary.

#include "headway/loopclose/loopclose.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/io/feature_io.hpp"
#include "headway/pipeline/frontend.hpp"

#ifndef HEADWAY_DATASETS_DIR
#define HEADWAY_DATASETS_DIR "datasets"
#endif

namespace headway::apps {
namespace fs = std::filesystem;
namespace {

struct LoopArgs {
  std::vector<std::string> workspaces;
  std::string vocabulary = std::string(HEADWAY_DATASETS_DIR) + "/vocabulary.hwv";
  std::string train, config;
  loopclose::LoopOptions options;
  loopclose::TrainOptions train_options;
  bool dump_config = false, quiet = false, progress = false;
};

void Train(const LoopArgs& a) {
  std::vector<core::FrameFeatures> frames;
  for (const auto& ws : a.workspaces) {
    auto f = io::ReadFeatures(fs::path(ws) / "features.hwf");
    frames.insert(frames.end(), f.begin(), f.end());
  }
  const core::Vocabulary v = loopclose::TrainVocabulary(frames, a.train_options);
  io::WriteVocabulary(a.train, v);
  if (!a.quiet) {
    std::printf("loopclose: vocabulary of %zu words (%d levels of %d) from %zu frames -> %s\n",
                v.words(), v.levels, v.branching, frames.size(), a.train.c_str());
  }
}

void Run(LoopArgs& a) {
  if (a.dump_config) return DumpOptions(a.options);
  if (a.workspaces.empty()) throw CLI::RequiredError("WS");
  if (!a.train.empty()) return Train(a);
  ProgressBar bar("loopclose", "keyframes", !a.quiet || a.progress);
  const pipeline::LoopcloseReport r =
      pipeline::Loopclose(a.workspaces.front(), a.vocabulary, a.options, bar.Callback());
  bar.Finish();
  if (!a.quiet) {
    std::printf("loopclose: %zu keyframes, %zu candidates, %zu verified loops; %.2f s\n",
                r.keyframes, r.result.candidates, r.result.loops.size(), r.result.seconds);
  }
}

}  // namespace

void AddLoopcloseCommand(CLI::App& root) {
  auto a = std::make_shared<LoopArgs>();
  CLI::App* cmd =
      root.add_subcommand("loopclose",
                          "Loop closures between keyframes: bag of binary words (vocabulary tree, "
                          "tf-idf, L1 score), temporal and spatial consistency, RANSAC + SVD + ICP "
                          "verification; writes loops.g2o and loops.txt");
  cmd->add_option("WS", a->workspaces, "Workspace (with --train: workspaces to train on)")
      ->expected(1, -1);
  cmd->add_option("--vocabulary", a->vocabulary, "Vocabulary file (.hwv)")->capture_default_str();
  cmd->add_option("--train", a->train,
                  "Train a vocabulary on the workspaces' features, write it here");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section loopclose)");
  cmd->add_option("--alpha", a->options.alpha, "Candidate when score >= alpha x score(previous)")
      ->capture_default_str();
  cmd->add_option("--min-inliers", a->options.min_inliers, "Inliers to accept a loop")
      ->capture_default_str();
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &a->progress);
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
