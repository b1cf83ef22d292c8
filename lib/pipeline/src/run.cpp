#include "headway/pipeline/run.hpp"

#include <fmt/printf.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "headway/io/atomic_file.hpp"
#include "headway/io/config.hpp"
#include "headway/io/error.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/run_cache.hpp"
#include "headway/pipeline/backend.hpp"
#include "headway/pipeline/evaluation.hpp"
#include "headway/pipeline/frontend.hpp"
#include "headway/pipeline/laser.hpp"
#include "headway/pipeline/maps.hpp"
#include "headway/pipeline/navigation.hpp"
#include "headway/pipeline/report.hpp"
#include "headway/pipeline/survey.hpp"
#include "headway/pipeline/workspace.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

// Every stage's options, as a run config sets them (defaults < the config's section).
struct RunOptions {
  features::ExtractOptions extract;
  features::MatchOptions match;
  odometry::OdometryOptions odometry;
  loopclose::LoopOptions loopclose;
  backend::OptimizeOptions optimize;
  std::string weights = "full", init = "chordal", loss = "auto";  // optimize's names
  octree::OctreeOptions octree;
  survey::ProfileOptions profile;
  laser::GridOptions grid;
  navigation::CostmapOptions costmap;
  PlanOptions plan;
  std::map<std::string, std::string> sections;  // stage -> its section's YAML text
  std::map<std::string, fs::path> files;        // stage -> run_config/<stage>.yaml
};

// Splits the config into run_config/<stage>.yaml (kept in the workspace, where the errors point)
// and loads every section now, so that a bad `plan` section fails before nine stages ran.
RunOptions LoadRunOptions(const fs::path& config, const fs::path& ws) {
  RunOptions o;
  if (config.empty()) return o;
  o.sections = io::SplitConfigSections(config, RunSections());
  const fs::path dir = ws / "run_config";
  for (const auto& [stage, text] : o.sections) {
    fs::create_directories(dir);
    const fs::path file = dir / (stage + ".yaml");
    io::WriteAtomically(file, [&](std::ostream& out) { out << text; });
    o.files[stage] = file;
    try {
      if (stage == "extract") io::LoadOptions(file, o.extract);
      if (stage == "match") io::LoadOptions(file, o.match);
      if (stage == "odometry") io::LoadOptions(file, o.odometry);
      if (stage == "loopclose") io::LoadOptions(file, o.loopclose);
      if (stage == "optimize") io::LoadOptions(file, o.optimize, o.weights, o.init, o.loss);
      if (stage == "octree") io::LoadOptions(file, o.octree);
      if (stage == "profile") io::LoadOptions(file, o.profile);
      if (stage == "grid") io::LoadOptions(file, o.grid);
      if (stage == "costmap") io::LoadOptions(file, o.costmap);
      if (stage == "plan") io::LoadOptions(file, o.plan);
    } catch (const std::exception& e) {
      throw io::DataError(config, "", "section '" + stage + "': " + e.what());
    }
  }
  return o;
}

// FNV-1a, for what a stage ran with.
std::string Hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  std::string buf;
  buf = fmt::sprintf("%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string PoseText(const std::optional<Eigen::Vector3d>& p) {
  if (!p) return "default";
  std::string buf;
  buf = fmt::sprintf("%.17g,%.17g,%.17g", p->x(), p->y(), p->z());
  return buf;
}

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// A stage is up to date when the manifest records it with the same run hash, every recorded
// input still has its checksum and every output exists.
bool UpToDate(const fs::path& ws, const std::string& stage, const std::string& hash) {
  if (!fs::exists(io::ManifestPath(ws))) return false;
  const io::Manifest m = io::ReadManifest(ws);
  const auto it = m.stages.find(stage);
  if (it == m.stages.end()) return false;
  const auto& r = it->second;
  const auto h = r.options.find("run_hash");
  if (h == r.options.end() || h->second != hash) return false;
  for (const auto& [file, sum] : r.inputs) {
    const fs::path p = fs::path(file).is_absolute() ? fs::path(file) : ws / file;
    if (!fs::exists(p) || io::FileChecksum(p) != sum) return false;
  }
  for (const auto& out : r.outputs) {
    if (!fs::exists(ws / out)) return false;
  }
  return true;
}

void StoreRunHash(const fs::path& ws, const std::string& stage, const std::string& hash) {
  if (!fs::exists(io::ManifestPath(ws))) return;
  io::Manifest m = io::ReadManifest(ws);
  auto it = m.stages.find(stage);
  if (it == m.stages.end()) return;
  it->second.options["run_hash"] = hash;
  io::WriteManifest(ws, m);
}

// The grid the cost map is built on: the laser's, else the octree's slice.
fs::path CostmapGrid(const fs::path& ws) {
  return fs::exists(ws / "grid.yaml") ? ws / "grid.yaml" : ws / "octree_grid.yaml";
}

// Runs one stage; returns a warning for the report (empty when none). Throws what the stage
// throws.
std::string RunStage(const std::string& stage, const RunRequest& request, const fs::path& seq,
                     const fs::path& ws, const RunOptions& o, const core::ProgressFn& progress,
                     io::RunCache& cache) {
  if (stage == "extract") Extract(seq, ws, o.extract, progress, &cache);
  if (stage == "match") Match(ws, o.match, progress, &cache);
  if (stage == "odometry") Odometry(ws, o.odometry, progress, &cache);
  if (stage == "loopclose") {
    Loopclose(ws, request.vocabulary, o.loopclose, progress, &cache);
    cache.DropFeatures();  // no later stage reads them
  }
  if (stage == "optimize") {
    OptimizeRequest r{ws, {}, {}, o.optimize, o.weights, o.init, o.loss};
    ResolveOptimizeNames(r);
    const OptimizeReport report = Optimize(r);
    if (!report.summary.converged) {
      // Written, and usable by the later stages; the report says so.
      return "the optimisation did not converge (" + report.summary.termination + ", " +
             std::to_string(report.summary.iterations) +
             " iterations); its outputs are written; raise --max-iterations";
    }
  }
  if (stage == "pose") BodyPose({ws, {}, {}, {}, {}, true});
  if (stage == "octree") Octree({ws, {}, false, o.octree, &cache}, progress);
  if (stage == "profile") Profile({ws, seq / "roadway.yaml", {}, o.profile});
  if (stage == "grid") {
    GridRequest r;
    r.input = ws;
    r.options = o.grid;
    Grid(r, progress);
  }
  if (stage == "costmap") Costmap({CostmapGrid(ws), ws, {}, 0.0, o.costmap});
  if (stage == "plan") {
    Plan({ws / "costmap.yaml", ws, request.start, request.goal, {}, {}, o.plan});
  }
  if (stage == "evaluate") {
    EvaluateRequest r;
    r.groundtruth = seq / "groundtruth.txt";
    r.estimate = DefaultPosesFile(ws);
    r.plot = ws / "ate.png";
    r.json = ws / "evaluation.json";
    r.rpe.unit = eval::DeltaUnit::kSeconds;
    const EvaluateReport report = Evaluate(r);
    const std::string text = eval::ToText(report.figures);
    io::WriteAtomically(ws / "evaluation.txt", [&](std::ostream& out) { out << text; });
    if (!report.no_rpe.empty()) return "no RPE: " + report.no_rpe;
  }
  return {};
}

}  // namespace

const std::vector<std::string>& RunStages() {
  static const std::vector<std::string> stages = {"extract",  "match",   "odometry", "loopclose",
                                                  "optimize", "pose",    "octree",   "profile",
                                                  "grid",     "costmap", "plan",     "evaluate"};
  return stages;
}

const std::vector<std::string>& RunSections() {
  static const std::vector<std::string> sections = {"extract",  "match",  "odometry", "loopclose",
                                                    "optimize", "octree", "profile",  "grid",
                                                    "costmap",  "plan"};
  return sections;
}

RunReport Run(const RunRequest& request, RunObserver& observer) {
  const auto& stages = RunStages();
  const auto from = std::find(stages.begin(), stages.end(), request.from);
  const auto to = std::find(stages.begin(), stages.end(), request.to);
  if (from == stages.end() || to == stages.end() || from > to) {
    throw std::invalid_argument("stages in order: extract ... evaluate");
  }
  // Resolved paths (symlinks, `.`, `..` and trailing separators gone): the up-to-date hashes do
  // not depend on how the sequence and the workspace were spelt.
  if (!fs::is_directory(request.sequence)) {
    throw io::DataError(request.sequence, "", "not a sequence folder");
  }
  RunReport report;
  report.sequence = fs::canonical(request.sequence);
  fs::create_directories(request.workspace);
  report.workspace = fs::canonical(request.workspace);
  const fs::path& seq = report.sequence;
  const fs::path& ws = report.workspace;
  // Temporaries of an earlier run killed hard (SIGKILL, power loss) are removed before resuming.
  io::SweepStaleTemporaries(ws);
  const RunOptions options = LoadRunOptions(request.config, ws);

  const auto t_start = std::chrono::steady_clock::now();
  const std::size_t n = static_cast<std::size_t>(to - from) + 1;
  io::RunCache cache(request.depth_cache_mb << 20);
  for (auto it = from; it <= to; ++it) {
    const std::string& stage = *it;
    const std::size_t index = static_cast<std::size_t>(it - from) + 1;
    StageResult r;
    r.name = stage;
    if (stage == "grid" && !fs::exists(seq / "laser.txt")) {
      r.status = "not applicable";
      r.message = "the sequence has no laser.txt";
    }
    if (stage == "profile" && !fs::exists(seq / "roadway.yaml")) {
      r.status = "not applicable";
      r.message = "the sequence has no roadway.yaml";
    }
    if (stage == "evaluate" && !fs::exists(seq / "groundtruth.txt")) {
      r.status = "not applicable";
      r.message = "the sequence has no groundtruth.txt";
    }
    // What the stage runs with: its section, and the files and poses it is pointed at.
    std::string what = stage + "\n" + seq.string() + "\n" + ws.string() + "\n";
    if (stage == "costmap") what += CostmapGrid(ws).filename().string() + "\n";
    if (stage == "plan") what += PoseText(request.start) + "|" + PoseText(request.goal) + "\n";
    const auto section = options.sections.find(stage);
    if (section != options.sections.end()) what += section->second;
    const std::string hash = Hash(what);
    if (r.status.empty() && !request.force && UpToDate(ws, stage, hash)) {
      r.status = "skipped";
      r.message = "up to date";
    }
    if (r.status.empty()) {
      observer.Starting(index, n, stage);
      const auto t0 = std::chrono::steady_clock::now();
      try {
        r.message = RunStage(stage, request, seq, ws, options, observer.Progress(stage), cache);
        r.status = "ran";
        StoreRunHash(ws, stage, hash);
      } catch (const std::exception& e) {
        r.message = e.what();
        // No route for the machine's footprint is a planning result, not a failed run.
        r.status = stage == "plan" && r.message.find("no path") != std::string::npos ? "no path"
                                                                                     : "failed";
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    r.peak_rss_mb = PeakRssMb();
    observer.Finished(index, n, r);
    report.stages.push_back(r);
    if (r.status == "failed") {
      report.failed = true;
      // Later stages need this one's files; plan and evaluate failures leave the rest valid.
      if (stage != "plan" && stage != "evaluate" && stage != "pose" && stage != "profile") break;
    }
  }
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  report.depth_cache_mb = static_cast<double>(cache.depth.bytes()) / (1 << 20);
  report.depth_cache_hits = cache.depth.hits();
  WriteRunReports(report);
  return report;
}

}  // namespace headway::pipeline
