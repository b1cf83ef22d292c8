// headway loopclose WS: loop closures between keyframes; `--train OUT WS...` builds a vocabulary.

#include "headway/loopclose/loopclose.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/feature_io.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/io/trajectory_io.hpp"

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
  const fs::path ws = a.workspaces.front();
  const io::Manifest manifest = io::ReadManifest(ws);
  const io::Sequence seq = io::ReadWorkspaceSequence(manifest);
  const auto frames = io::ReadFeatures(ws / "features.hwf");
  if (!fs::exists(ws / "graph.g2o")) {
    throw io::DataError(ws / "graph.g2o", "", "missing: run `headway odometry WS` first");
  }
  const auto graph = io::ReadPoseGraph3(ws / "graph.g2o").graph;
  const auto keyframes = io::ReadKeyframes(ws / "keyframes.txt");
  const core::Vocabulary vocabulary = io::ReadVocabulary(a.vocabulary);
  ProgressBar bar("loopclose", "keyframes", !a.quiet || a.progress);
  const auto r =
      loopclose::DetectLoops(io::SequenceFrames(seq), seq.camera.intrinsics, frames, keyframes,
                             graph, vocabulary, a.options, {}, bar.Callback());
  bar.Finish();
  core::PoseGraph3 with_loops = graph;
  std::string table = "# from to score inliers\n";
  for (const auto& l : r.loops) {
    with_loops.edges.push_back({l.from, l.to, l.T_from_to, l.information});
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%d %d %.4f %d\n", l.from, l.to, l.score, l.inliers);
    table += buf;
  }
  io::WritePoseGraph3(ws / "loops.g2o", with_loops);
  io::WriteAtomically(ws / "loops.txt", [&](std::ostream& o) { o << table; });
  io::RecordStage(ws, "loopclose", FlattenOptions(a.options),
                  {ws / "features.hwf", ws / "graph.g2o", ws / "keyframes.txt", a.vocabulary},
                  {"loops.g2o", "loops.txt"});
  if (!a.quiet) {
    std::printf("loopclose: %zu keyframes, %zu candidates, %zu verified loops; %.2f s\n",
                keyframes.size(), r.candidates, r.loops.size(), r.seconds);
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
