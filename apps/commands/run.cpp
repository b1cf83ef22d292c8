// headway run SEQ --out WS: pipeline::Run, with its progress printed.
// headway batch LIST: many sequences, one `headway run` process each, bounded by cores.

#include "headway/pipeline/run.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "commands/commands.hpp"
#include "commands/footprint.hpp"
#include "commands/progress.hpp"
#include "headway/io/error.hpp"
#include "headway/pipeline/import.hpp"

#ifndef HEADWAY_DATASETS_DIR
#define HEADWAY_DATASETS_DIR "datasets"
#endif

extern char** environ;

namespace headway::apps {

void AddAllCommands(CLI::App& root) {
  AddSimulateCommand(root);
  AddImportCommand(root);
  AddExtractCommand(root);
  AddMatchCommand(root);
  AddOdometryCommand(root);
  AddLoopcloseCommand(root);
  AddOptimizeCommand(root);
  AddPoseCommand(root);
  AddOctreeCommand(root);
  AddProfileCommand(root);
  AddExportCommand(root);
  AddGridCommand(root);
  AddCostmapCommand(root);
  AddPlanCommand(root);
  AddEvaluateCommand(root);
  AddRunCommand(root);
  AddBatchCommand(root);
}

namespace fs = std::filesystem;
namespace {

struct RunArgs {
  std::string sequence, out, config, from = "extract", to = "evaluate", start, goal;
  bool quiet = false, verbose = false, force = false;
  std::size_t depth_cache_mb = pipeline::RunRequest{}.depth_cache_mb;
};

// Prints the run's progress: a line as each stage starts and ends, a progress bar over its
// frames, pairs, keyframes or scans, and with -v the stage's summary file.
class RunPrinter : public pipeline::RunObserver {
 public:
  RunPrinter(const RunArgs& a, fs::path workspace) : a_(a), ws_(std::move(workspace)) {}
  void Starting(std::size_t index, std::size_t count, const std::string& stage) override {
    if (a_.quiet) return;
    std::printf("run: [%zu/%zu] %s ...\n", index, count, stage.c_str());
    std::fflush(stdout);
  }
  core::ProgressFn Progress(const std::string& stage) override {
    static const std::map<std::string, std::string> kUnits = {
        {"extract", "frames"},      {"match", "pairs"},   {"odometry", "frames"},
        {"loopclose", "keyframes"}, {"octree", "frames"}, {"grid", "scans"}};
    const auto unit = kUnits.find(stage);
    if (unit == kUnits.end()) return {};
    bar_ = std::make_unique<ProgressBar>(stage, unit->second, !a_.quiet && !a_.verbose);
    return bar_->Callback();
  }
  void Finished(std::size_t index, std::size_t count, const pipeline::StageResult& r) override {
    bar_.reset();
    if (a_.quiet) return;
    std::printf("run: [%zu/%zu] %s: %s%s%s (%.2f s)\n", index, count, r.name.c_str(),
                r.status.c_str(), r.message.empty() ? "" : ": ", r.message.c_str(), r.seconds);
    const fs::path summary = ws_ / (r.name + "_summary.txt");
    if (a_.verbose && r.status == "ran" && fs::exists(summary)) {
      std::ifstream in(summary);
      std::printf("%s", std::string(std::istreambuf_iterator<char>(in), {}).c_str());
    }
    std::fflush(stdout);
  }

 private:
  const RunArgs& a_;
  fs::path ws_;
  std::unique_ptr<ProgressBar> bar_;
};

void Run(const RunArgs& a) {
  if (a.sequence.empty()) throw CLI::RequiredError("SEQ");
  if (a.out.empty()) throw CLI::RequiredError("--out");
  const auto& stages = pipeline::RunStages();
  const auto from = std::find(stages.begin(), stages.end(), a.from);
  const auto to = std::find(stages.begin(), stages.end(), a.to);
  if (from == stages.end() || to == stages.end() || from > to) {
    throw CLI::ValidationError("--from/--to", "stages in order: extract ... evaluate");
  }
  pipeline::RunRequest request;
  request.sequence = a.sequence;
  // A recording: imported into WS/sequence first (once; a later run reuses it).
  if (pipeline::IsRecording(a.sequence)) {
    const fs::path seq = fs::path(a.out) / "sequence";
    if (!fs::exists(seq)) {
      pipeline::ImportRequest import;
      import.bag = a.sequence;
      import.out = seq;
      const pipeline::ImportReport r = pipeline::Import(import);
      if (!a.quiet) {
        std::printf("run: imported %zu colour and %zu depth frames from %s into %s\n", r.rgb,
                    r.depth, a.sequence.c_str(), seq.c_str());
      }
    }
    request.sequence = seq;
  }
  request.workspace = a.out;
  request.config = a.config;
  request.vocabulary = fs::path(HEADWAY_DATASETS_DIR) / "vocabulary.hwv";
  request.from = a.from;
  request.to = a.to;
  if (!a.start.empty()) request.start = ParsePose("--start", a.start);
  if (!a.goal.empty()) request.goal = ParsePose("--goal", a.goal);
  request.force = a.force;
  request.depth_cache_mb = a.depth_cache_mb;
  RunPrinter printer(a, a.out);
  const pipeline::RunReport report = pipeline::Run(request, printer);
  if (!a.quiet) {
    std::printf("run: %.1f s; report in %s\n", report.seconds,
                (report.workspace / "report.html").c_str());
  }
  for (const auto& r : report.stages) {
    if (r.status == "failed") throw std::runtime_error("stage " + r.name + " failed: " + r.message);
  }
}

struct BatchArgs {
  std::string list, config;
  int jobs = 0;
};

// LIST: lines `SEQ [WS]` (WS defaults to the sequence folder's name beside LIST); `#` comments.
void Batch(const BatchArgs& a) {
  std::ifstream in(a.list);
  if (!in) throw io::DataError(a.list, "", "missing or unreadable");
  std::vector<std::pair<std::string, std::string>> jobs;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string seq, ws, rest;
    s >> seq >> ws;
    if (s >> rest)
      throw io::DataError(a.list, "line " + std::to_string(number), "expected `SEQ [WS]`");
    if (ws.empty())
      ws = (fs::path(a.list).parent_path() / fs::path(seq).filename()).string() + "_ws";
    jobs.emplace_back(seq, ws);
  }
  const int slots =
      a.jobs > 0 ? a.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::map<pid_t, std::size_t> running;
  std::vector<int> status(jobs.size(), -1);
  std::size_t next = 0;
  auto wait_one = [&]() {
    int st = 0;
    const pid_t pid = ::wait(&st);
    if (pid <= 0) return;
    const std::size_t j = running[pid];
    running.erase(pid);
    status[j] = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
    std::printf(
        "batch: %s -> %s: %s\n", jobs[j].first.c_str(), jobs[j].second.c_str(),
        status[j] == 0 ? "done" : ("failed (exit " + std::to_string(status[j]) + ")").c_str());
    std::fflush(stdout);
  };
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < slots) {
      std::vector<std::string> args{self, "run", jobs[next].first, "--out", jobs[next].second,
                                    "-q"};
      if (!a.config.empty()) args.insert(args.end(), {"--config", a.config});
      std::vector<char*> argv;
      for (auto& s : args) argv.push_back(s.data());
      argv.push_back(nullptr);
      pid_t pid = 0;
      if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
        throw std::runtime_error("batch: cannot start " + self);
      }
      running[pid] = next++;
    }
    wait_one();
  }
  int failed = 0;
  for (int s : status) failed += s != 0;
  std::printf("batch: %zu runs, %d failed\n", jobs.size(), failed);
  if (failed) throw std::runtime_error(std::to_string(failed) + " of the runs failed");
}

}  // namespace

void AddRunCommand(CLI::App& root) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = root.add_subcommand(
      "run",
      "Every stage in order on one sequence (extract ... plan, grid with laser data, evaluate with "
      "ground truth), skipping stages that are up to date; writes report.json and report.html");
  cmd->add_option("SEQ", a->sequence, "Sequence folder");
  cmd->add_option("--out", a->out, "Workspace");
  cmd->add_option("--config", a->config,
                  "One YAML file, a section per stage (extract, match, odometry, loopclose, "
                  "optimize, octree, grid, costmap, plan; see each `--dump-config`)");
  cmd->add_option("--from", a->from, "First stage")->capture_default_str();
  cmd->add_option("--to", a->to, "Last stage")->capture_default_str();
  cmd->add_option("--start", a->start, "Plan start x,y,yaw (default the first keyframe)");
  cmd->add_option("--goal", a->goal, "Plan goal x,y,yaw (default the last keyframe)");
  cmd->add_flag("--force", a->force, "Run every stage even when up to date");
  cmd->add_option("--depth-cache", a->depth_cache_mb,
                  "MiB of decoded depth images kept for the later stages (0: none)")
      ->check(CLI::Range(0.0, 1048576.0))  // up to 1 TiB; a negative one is refused
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->add_flag("-v,--verbose", a->verbose, "Print every stage's own output");
  cmd->callback([a]() { Run(*a); });
}

void AddBatchCommand(CLI::App& root) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* cmd = root.add_subcommand(
      "batch",
      "`headway run` on every sequence of LIST (lines `SEQ [WS]`), one process each, at "
      "most --jobs at once");
  cmd->add_option("LIST", a->list, "Text file of sequences")->required();
  cmd->add_option("--config", a->config, "Run config for every sequence");
  cmd->add_option("--jobs", a->jobs, "Runs at once (default: the number of cores)")
      ->check(NonNegative());
  cmd->callback([a]() { Batch(*a); });
}

}  // namespace headway::apps
