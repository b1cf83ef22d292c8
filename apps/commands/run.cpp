// headway run SEQ --out WS: every stage in order on one sequence, skipping stages whose inputs and
// options have not changed, then report.json and a self-contained report.html.
// headway batch LIST: many sequences, one `headway run` process each, bounded by cores.

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "commands/commands.hpp"
#include "commands/workspace.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/config.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/map_server.hpp"
#include "headway/render/map_images.hpp"

extern char** environ;

namespace headway::apps {

void AddAllCommands(CLI::App& root) {
  AddSimulateCommand(root);
  AddExtractCommand(root);
  AddMatchCommand(root);
  AddOdometryCommand(root);
  AddLoopcloseCommand(root);
  AddOptimizeCommand(root);
  AddPoseCommand(root);
  AddOctreeCommand(root);
  AddGridCommand(root);
  AddCostmapCommand(root);
  AddPlanCommand(root);
  AddEvaluateCommand(root);
  AddRunCommand(root);
  AddBatchCommand(root);
}

namespace fs = std::filesystem;
namespace {

// Stages that report progress over their frames, pairs, keyframes or scans.
bool HasProgress(const std::string& stage) {
  for (const char* s : {"extract", "match", "odometry", "loopclose", "octree", "grid"}) {
    if (stage == s) return true;
  }
  return false;
}

const std::vector<std::string> kStages = {"extract",  "match", "odometry", "loopclose",
                                          "optimize", "pose",  "octree",   "grid",
                                          "costmap",  "plan",  "evaluate"};
// Sections a run config may hold (the stages that take options).
const std::vector<std::string> kSections = {"extract", "match", "odometry", "loopclose", "optimize",
                                            "octree",  "grid",  "costmap",  "plan"};

struct RunArgs {
  std::string sequence, out, config, from = "extract", to = "evaluate", start, goal;
  bool quiet = false, verbose = false, force = false;
};

struct StageResult {
  std::string name, status, message;  // status: ran, skipped (up to date), not applicable, failed
  double seconds = 0.0;
  double peak_rss_mb = 0.0;  // the process's peak resident memory after the stage
};

// FNV-1a, for the options a stage ran with.
std::string Hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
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
  io::Manifest m = io::ReadManifest(ws);
  auto it = m.stages.find(stage);
  if (it == m.stages.end()) return;
  it->second.options["run_hash"] = hash;
  io::WriteManifest(ws, m);
}

// Runs one stage in this process through the same command line a user would type.
void Invoke(const std::vector<std::string>& args) {
  CLI::App app{"headway", "headway"};
  app.require_subcommand(1);
  AddAllCommands(app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.parse(reversed);
}

std::map<std::string, std::string> ReadSummary(const fs::path& file) {
  std::map<std::string, std::string> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos || line[0] == '#') continue;
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    out[line.substr(0, colon)] = value;
  }
  return out;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Base64(const std::vector<unsigned char>& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = bytes[i] << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (bytes[i] << 16) | (bytes[i + 1] << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

std::vector<unsigned char> ReadBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteReports(const fs::path& ws, const fs::path& seq, const std::vector<StageResult>& stages,
                  double total_s) {
  const std::vector<std::pair<std::string, std::string>> summaries = {
      {"odometry", "odometry_summary.txt"},
      {"optimize", "optimize_summary.txt"},
      {"octree", "octree_summary.txt"},
      {"grid", "grid_summary.txt"},
      {"plan", "plan_summary.txt"}};
  std::ostringstream json;
  json << "{\n  \"sequence\": " << JsonString(seq.string())
       << ",\n  \"workspace\": " << JsonString(fs::absolute(ws).string())
       << ",\n  \"seconds_total\": " << total_s << ",\n  \"stages\": [\n";
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const auto& s = stages[i];
    json << "    {\"name\": " << JsonString(s.name) << ", \"status\": " << JsonString(s.status)
         << ", \"seconds\": " << s.seconds << ", \"peak_rss_mb\": " << s.peak_rss_mb
         << ", \"message\": " << JsonString(s.message) << "}" << (i + 1 < stages.size() ? "," : "")
         << "\n";
  }
  json << "  ],\n  \"summaries\": {";
  bool first = true;
  for (const auto& [stage, file] : summaries) {
    if (!fs::exists(ws / file)) continue;
    json << (first ? "\n" : ",\n") << "    " << JsonString(stage) << ": {";
    first = false;
    bool f2 = true;
    for (const auto& [k, v] : ReadSummary(ws / file)) {
      json << (f2 ? "" : ", ") << JsonString(k) << ": " << JsonString(v);
      f2 = false;
    }
    json << "}";
  }
  json << "\n  },\n  \"evaluation\": ";
  if (fs::exists(ws / "evaluation.json")) {
    const auto bytes = ReadBytes(ws / "evaluation.json");
    json << std::string(bytes.begin(), bytes.end());
  } else {
    json << "null";
  }
  json << "\n}\n";
  io::WriteAtomically(ws / "report.json", [&](std::ostream& o) { o << json.str(); });

  // report.html: the same, with the pictures inline.
  std::ostringstream html;
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>Headway run report</title>"
          "<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:"
          "collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}th{background:#eee}"
          "img{width:100%;border:1px solid #ccc;image-rendering:pixelated}h2{margin-top:1.5em}"
          "figure{margin:0}"
          ".pics{display:grid;grid-template-columns:1fr 1fr;gap:1em}details{margin:0.5em 0}"
          "summary{cursor:pointer;font-weight:bold}</style>"
          "</head><body><h1>Headway run report</h1>";
  html << "<p>Sequence <code>" << seq.string() << "</code>, workspace <code>"
       << fs::absolute(ws).string() << "</code>, " << total_s << " s in all.</p>";
  // Key figures first, then the pictures, then the details.
  auto summary_value = [&](const std::string& file, const std::string& key) -> std::string {
    if (!fs::exists(ws / file)) return "";
    for (const auto& [k, v] : ReadSummary(ws / file))
      if (k == key) return v;
    return "";
  };
  std::vector<std::pair<std::string, std::string>> figures;
  auto figure = [&](const std::string& name, const std::string& value) {
    if (!value.empty()) figures.emplace_back(name, value);
  };
  figure("frames", summary_value("odometry_summary.txt", "frames"));
  figure("keyframes", summary_value("odometry_summary.txt", "keyframes"));
  figure("frames lost by the odometry", summary_value("odometry_summary.txt", "lost_frames"));
  if (fs::exists(ws / "loops.txt")) {
    std::size_t loops = 0;
    std::ifstream in(ws / "loops.txt");
    for (std::string line; std::getline(in, line);) loops += !line.empty() && line[0] != '#';
    figure("loops closed", std::to_string(loops));
  }
  if (fs::exists(ws / "evaluation.txt")) {
    std::ifstream in(ws / "evaluation.txt");
    for (std::string key, value, unit; in >> key >> value && std::getline(in, unit);) {
      if (key == "absolute_translational_error.rmse") figure("ATE RMSE", value + unit);
      if (key == "translational_error.rmse") figure("RPE translation RMSE", value + unit);
      if (key == "rotational_error.rmse") figure("RPE rotation RMSE", value + unit);
    }
  }
  figure("global path length (m)", summary_value("plan_summary.txt", "path_length_m"));
  figure("local planner outcome", summary_value("plan_summary.txt", "local_outcome"));
  figure("local planner minimum clearance (m)",
         summary_value("plan_summary.txt", "local_min_clearance_m"));
  if (!figures.empty()) {
    html << "<h2>Key figures</h2><table>";
    for (const auto& [k, v] : figures) html << "<tr><td>" << k << "</td><td>" << v << "</td></tr>";
    html << "</table>";
  }
  std::ostringstream pictures;
  auto image = [&](const std::string& title, const std::vector<unsigned char>& png) {
    if (png.empty()) return;
    pictures << "<figure><img alt=\"" << title << "\" src=\"data:image/png;base64," << Base64(png)
             << "\"><figcaption>" << title << "</figcaption></figure>";
  };
  if (fs::exists(ws / "ate.png"))
    image("Trajectory against the ground truth", ReadBytes(ws / "ate.png"));
  if (fs::exists(ws / "grid.yaml"))
    image("Laser grid",
          io::EncodePicture(render::RenderOccupancy(io::ReadOccupancyMap(ws / "grid.yaml"))));
  if (fs::exists(ws / "plan.png")) image("Cost map and plan", ReadBytes(ws / "plan.png"));
  if (fs::exists(ws / "octree_top.png"))
    image("Octree slice and cloud from above", ReadBytes(ws / "octree_top.png"));
  if (!pictures.str().empty())
    html << "<h2>Pictures</h2><div class=\"pics\">" << pictures.str() << "</div>";
  html << "<h2>Stages</h2><table><tr><th>stage</th><th>status</th><th>seconds</th>"
          "<th>peak memory (MB)</th><th>note</th></tr>";
  for (const auto& s : stages) {
    html << "<tr><td>" << s.name << "</td><td>" << s.status << "</td><td>" << s.seconds
         << "</td><td>" << s.peak_rss_mb << "</td><td>" << s.message << "</td></tr>";
  }
  html << "</table>";
  if (fs::exists(ws / "evaluation.txt")) {
    html << "<details><summary>Accuracy against the ground truth, in full</summary><pre>";
    const auto b = ReadBytes(ws / "evaluation.txt");
    html << std::string(b.begin(), b.end()) << "</pre></details>";
  }
  for (const auto& [stage, file] : summaries) {
    if (!fs::exists(ws / file)) continue;
    html << "<details><summary>" << stage << " summary</summary><table>";
    for (const auto& [k, v] : ReadSummary(ws / file))
      html << "<tr><td>" << k << "</td><td>" << v << "</td></tr>";
    html << "</table></details>";
  }
  html << "</body></html>\n";
  io::WriteAtomically(ws / "report.html", [&](std::ostream& o) { o << html.str(); });
}

void Run(const RunArgs& a) {
  if (a.sequence.empty()) throw CLI::RequiredError("SEQ");
  if (a.out.empty()) throw CLI::RequiredError("--out");
  const auto from = std::find(kStages.begin(), kStages.end(), a.from);
  const auto to = std::find(kStages.begin(), kStages.end(), a.to);
  if (from == kStages.end() || to == kStages.end() || from > to) {
    throw CLI::ValidationError("--from/--to", "stages in order: extract ... evaluate");
  }
  // Resolved paths (symlinks, `.`, `..` and trailing separators gone): the stages' command lines,
  // and so the up-to-date hashes, do not depend on how SEQ and --out were spelt.
  if (!fs::is_directory(a.sequence)) throw io::DataError(a.sequence, "", "not a sequence folder");
  const fs::path seq = fs::canonical(a.sequence);
  fs::create_directories(a.out);
  const fs::path ws = fs::canonical(a.out);
  // Temporaries of an earlier run killed hard (SIGKILL, power loss) are removed before resuming.
  io::SweepStaleTemporaries(ws);
  std::map<std::string, std::string> sections;
  if (!a.config.empty()) sections = io::SplitConfigSections(a.config, kSections);
  const fs::path config_dir = ws / "run_config";
  // The whole config is checked before the first stage runs: each section is loaded by its
  // stage (unknown keys, wrong types), so that a bad `plan` section fails now, not after nine
  // stages, and the error names the user's file.
  for (const auto& [stage, text] : sections) {
    fs::create_directories(config_dir);
    const fs::path file = config_dir / (stage + ".yaml");
    io::WriteAtomically(file, [&](std::ostream& o) { o << text; });
    std::fflush(stdout);
    const int saved = ::dup(1);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1);
    std::string error;
    try {
      Invoke({stage, "--config", file.string(), "--dump-config"});
    } catch (const std::exception& e) {
      error = e.what();
    }
    std::fflush(stdout);
    ::dup2(saved, 1);
    ::close(saved);
    if (null >= 0) ::close(null);
    if (!error.empty()) throw io::DataError(a.config, "", "section '" + stage + "': " + error);
  }
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<StageResult> results;
  bool failed = false;
  const std::size_t n = static_cast<std::size_t>(to - from) + 1;
  for (auto it = from; it <= to; ++it) {
    const std::string& stage = *it;
    StageResult r;
    r.name = stage;
    // The stage's command line.
    std::vector<std::string> args{stage};
    std::string extra;
    if (stage == "extract") {
      args.insert(args.end(), {seq.string(), "--out", ws.string()});
    } else if (stage == "grid") {
      if (!fs::exists(seq / "laser.txt")) {
        r.status = "not applicable";
        r.message = "the sequence has no laser.txt";
      }
      args.push_back(ws.string());
    } else if (stage == "costmap") {
      const fs::path grid =
          fs::exists(ws / "grid.yaml") ? ws / "grid.yaml" : ws / "octree_grid.yaml";
      args.insert(args.end(), {grid.string(), "--out", ws.string()});
      extra = grid.filename().string();
    } else if (stage == "plan") {
      args.insert(args.end(), {(ws / "costmap.yaml").string(), "--out", ws.string()});
      if (!a.start.empty()) args.insert(args.end(), {"--start", a.start});
      if (!a.goal.empty()) args.insert(args.end(), {"--goal", a.goal});
      extra = a.start + "|" + a.goal;
    } else if (stage == "evaluate") {
      if (!fs::exists(seq / "groundtruth.txt")) {
        r.status = "not applicable";
        r.message = "the sequence has no groundtruth.txt";
      }
      args.insert(
          args.end(),
          {"--gt", (seq / "groundtruth.txt").string(), "--est", DefaultPosesFile(ws).string(),
           "--json", (ws / "evaluation.json").string(), "--plot", (ws / "ate.png").string()});
    } else {
      args.push_back(ws.string());
    }
    const auto section = sections.find(stage);
    if (section != sections.end()) {
      fs::create_directories(config_dir);
      const fs::path file = config_dir / (stage + ".yaml");
      io::WriteAtomically(file, [&](std::ostream& o) { o << section->second; });
      args.insert(args.end(), {"--config", file.string()});
      extra += section->second;
    }
    if (!a.verbose && stage != "evaluate") args.push_back("-q");
    if (!a.quiet && !a.verbose && HasProgress(stage)) args.push_back("--progress");
    const std::string hash = Hash(extra + "|" + [&] {
      std::string s;
      for (const auto& x : args) s += x + " ";
      return s;
    }());
    const std::size_t index = static_cast<std::size_t>(it - from) + 1;
    if (r.status.empty() && !a.force && UpToDate(ws, stage, hash)) {
      r.status = "skipped";
      r.message = "up to date";
    }
    if (r.status.empty()) {
      if (!a.quiet) {
        std::printf("run: [%zu/%zu] %s ...\n", index, n, stage.c_str());
        std::fflush(stdout);
      }
      const auto t0 = std::chrono::steady_clock::now();
      try {
        if (stage == "evaluate") {
          // Keep the text report for report.html.
          std::fflush(stdout);
          const int saved = ::dup(1);
          // Through a temporary file, renamed only when evaluate succeeded: a failed rerun
          // leaves the previous evaluation.txt as it was.
          io::AtomicFile txt(ws / "evaluation.txt");
          FILE* f = std::fopen(txt.temp_path().c_str(), "w");
          if (!f) throw io::DataError(txt.temp_path(), "", "cannot write");
          ::dup2(::fileno(f), 1);
          auto restore = [&]() {
            std::fflush(stdout);
            ::dup2(saved, 1);
            ::close(saved);
            return std::fclose(f) == 0;
          };
          try {
            Invoke(args);
          } catch (...) {
            restore();
            throw;
          }
          if (!restore()) throw io::DataError(txt.temp_path(), "", "write failed");
          txt.Commit();
        } else {
          Invoke(args);
        }
        r.status = "ran";
        if (fs::exists(io::ManifestPath(ws))) StoreRunHash(ws, stage, hash);
      } catch (const CLI::ParseError& e) {
        r.status = "failed";
        r.message = e.what();
      } catch (const NotConverged& e) {
        // Written, and usable by the later stages; the report says so.
        r.status = "ran";
        r.message = e.what();
        if (fs::exists(io::ManifestPath(ws))) StoreRunHash(ws, stage, hash);
      } catch (const std::exception& e) {
        r.message = e.what();
        // No route for the machine's footprint is a planning result, not a failed run.
        r.status = stage == "plan" && r.message.find("no path") != std::string::npos ? "no path"
                                                                                     : "failed";
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    r.peak_rss_mb = PeakRssMb();
    if (!a.quiet) {
      std::printf("run: [%zu/%zu] %s: %s%s%s (%.2f s)\n", index, n, stage.c_str(), r.status.c_str(),
                  r.message.empty() ? "" : ": ", r.message.c_str(), r.seconds);
      std::fflush(stdout);
    }
    results.push_back(r);
    if (r.status == "failed") {
      failed = true;
      // Later stages need this one's files; plan and evaluate failures leave the rest valid.
      if (stage != "plan" && stage != "evaluate" && stage != "pose") break;
    }
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  WriteReports(ws, seq, results, total);
  if (!a.quiet) std::printf("run: %.1f s; report in %s\n", total, (ws / "report.html").c_str());
  if (failed) {
    for (const auto& r : results) {
      if (r.status == "failed")
        throw std::runtime_error("stage " + r.name + " failed: " + r.message);
    }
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
  cmd->add_option("--jobs", a->jobs, "Runs at once (default: the number of cores)");
  cmd->callback([a]() { Batch(*a); });
}

}  // namespace headway::apps
