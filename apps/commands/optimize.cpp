// headway optimize WS | FILE.g2o --out DIR: pose-graph optimisation with Ceres.

#include "headway/backend/optimize.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/trajectory_io.hpp"

namespace headway::apps {
namespace fs = std::filesystem;
namespace {

struct OptimizeArgs {
  std::string input, out, graph, config;
  backend::OptimizeOptions options;
  std::string weights = "full", init = "chordal", loss = "auto";
  bool dump_config = false, quiet = false, verbose = false;
};

void Parse(OptimizeArgs& a) {
  a.options.weights =
      a.weights == "isotropic" ? backend::Weights::kIsotropic : backend::Weights::kFull;
  a.options.init = a.init == "file" ? backend::Init::kFile : backend::Init::kChordal;
  a.options.loop_loss = a.loss == "huber"    ? backend::Loss::kHuber
                        : a.loss == "cauchy" ? backend::Loss::kCauchy
                                             : backend::Loss::kNone;
  if (a.weights != "full" && a.weights != "isotropic") {
    throw CLI::ValidationError("--weights", "full or isotropic");
  }
  if (a.init != "chordal" && a.init != "file")
    throw CLI::ValidationError("--init", "chordal or file");
  if (a.loss != "auto" && a.loss != "none" && a.loss != "huber" && a.loss != "cauchy") {
    throw CLI::ValidationError("--loop-loss", "auto, none, huber or cauchy");
  }
}

std::string Report(const backend::OptimizeSummary& s, std::size_t vertices, std::size_t edges,
                   int composed) {
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "vertices: %zu\nedges: %zu\ncomposed_initial_vertices: %d\n"
                "initial_cost: %.10g\nfinal_cost: %.10g\ninitial_sesync_objective: %.10g\n"
                "final_sesync_objective: %.10g\niterations: %d\nconverged: %s\n"
                "init_seconds: %.4f\nsolve_seconds: %.4f\ntermination: %s\n",
                vertices, edges, composed, s.initial_cost, s.final_cost, s.initial_objective,
                s.final_objective, s.iterations, s.converged ? "true" : "false", s.init_seconds,
                s.solve_seconds, s.termination.c_str());
  return buf;
}

// Every frame's pose: its odometry relative to the latest keyframe, composed onto that
// keyframe's optimised pose.
core::Trajectory FrameTrajectory(const core::PoseGraph3& graph, const fs::path& ws) {
  const auto odometry = io::ReadTumTrajectory(ws / "odometry.txt");
  const auto keyframes = io::ReadKeyframes(ws / "keyframes.txt");
  core::Trajectory out;
  std::size_t k = 0;
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    while (k + 1 < keyframes.size() && keyframes[k + 1].frame <= i) ++k;
    const auto kf = keyframes.at(k).frame;
    const auto it = graph.vertices.find(static_cast<int>(kf));
    if (it == graph.vertices.end()) throw std::invalid_argument("keyframe without a vertex");
    out.Add(odometry[i].stamp, it->second * (odometry[kf].pose.Inverse() * odometry[i].pose));
  }
  return out;
}

void Run(OptimizeArgs& a) {
  if (a.dump_config) {
    io::ConfigWriter writer;
    backend::Fields(writer, a.options, a.weights, a.init, a.loss);
    std::printf("%s", writer.Text().c_str());
    return;
  }
  if (a.input.empty()) throw CLI::RequiredError("WS or FILE.g2o");
  const fs::path input = a.input;
  const bool workspace = fs::is_directory(input);
  // Detected loops may be false: a workspace's loop edges get a Cauchy loss by default; a
  // benchmark file's edges are all trusted (its optimum is the published one).
  if (a.loss == "auto") a.loss = workspace ? "cauchy" : "none";
  Parse(a);
  fs::path graph_file = a.graph;
  fs::path out = a.out;
  if (workspace) {
    if (graph_file.empty()) {
      graph_file = fs::exists(input / "loops.g2o") ? input / "loops.g2o" : input / "graph.g2o";
    }
    if (out.empty()) out = input;
  } else {
    graph_file = input;
    if (out.empty()) throw CLI::RequiredError("--out (for a plain g2o file)");
  }
  if (!fs::exists(graph_file)) {
    throw io::DataError(graph_file, "", "missing: run `headway odometry WS` first");
  }
  std::string report;  // the output folder is made only once the graph read and solved
  backend::OptimizeSummary summary;
  if (io::DetectG2oDimension(graph_file) == io::G2oDimension::k3D) {
    const auto file = io::ReadPoseGraph3(graph_file);
    if (a.options.weights == backend::Weights::kFull) io::CheckFullInformation(graph_file, file);
    const auto r = backend::OptimizePoseGraph(file.graph, a.options);
    fs::create_directories(out);
    io::WritePoseGraph3(out / "optimized.g2o", r.graph);
    report =
        Report(r.summary, r.graph.vertices.size(), r.graph.edges.size(), file.composed_vertices);
    summary = r.summary;
    if (a.verbose) std::printf("%s\n", r.summary.full_report.c_str());
    if (workspace && fs::exists(input / "odometry.txt") && fs::exists(input / "keyframes.txt")) {
      io::WriteTumTrajectory(out / "trajectory.txt", FrameTrajectory(r.graph, input));
    }
  } else {
    const auto file = io::ReadPoseGraph2(graph_file);
    if (a.options.weights == backend::Weights::kFull) io::CheckFullInformation(graph_file, file);
    const auto r = backend::OptimizePoseGraph(file.graph, a.options);
    fs::create_directories(out);
    io::WritePoseGraph2(out / "optimized.g2o", r.graph);
    report =
        Report(r.summary, r.graph.vertices.size(), r.graph.edges.size(), file.composed_vertices);
    summary = r.summary;
    if (a.verbose) std::printf("%s\n", r.summary.full_report.c_str());
  }
  io::WriteAtomically(out / "optimize_summary.txt", [&](std::ostream& o) { o << report; });
  if (workspace && fs::exists(io::ManifestPath(input))) {
    std::map<std::string, std::string> options{
        {"optimize.weights", a.weights}, {"optimize.init", a.init}, {"optimize.loop_loss", a.loss}};
    std::vector<std::string> outputs{"optimized.g2o", "optimize_summary.txt"};
    if (fs::exists(out / "trajectory.txt")) outputs.push_back("trajectory.txt");
    io::RecordStage(input, "optimize", options, {graph_file}, outputs);
  }
  if (!a.quiet) std::printf("%s", report.c_str());
  if (!summary.converged) {
    throw NotConverged("the optimisation did not converge (" + summary.termination + ", " +
                       std::to_string(summary.iterations) +
                       " iterations); its outputs are written; raise --max-iterations");
  }
}

}  // namespace

void AddOptimizeCommand(CLI::App& root) {
  auto a = std::make_shared<OptimizeArgs>();
  CLI::App* cmd = root.add_subcommand(
      "optimize",
      "Pose-graph optimisation (SE(3) or SE(2)) with Ceres: Levenberg-Marquardt, "
      "SuiteSparse, from a chordal initialisation; any g2o file or a workspace");
  cmd->add_option("INPUT", a->input, "Workspace (loops.g2o, else graph.g2o) or a g2o file");
  cmd->add_option("--out", a->out, "Output folder (default: the workspace)");
  cmd->add_option("--graph", a->graph, "Graph file to optimise in a workspace");
  AddConfigOption(
      cmd, a->config,
      [a](const std::string& file) {
        io::ConfigReader reader(file);
        backend::Fields(reader, a->options, a->weights, a->init, a->loss);
        reader.Finish();
      },
      "YAML options (section optimize)");
  cmd->add_option("--weights", a->weights, "full (information matrices) or isotropic (SE-Sync)")
      ->capture_default_str();
  cmd->add_option("--init", a->init, "chordal or file (the file's own vertices)")
      ->capture_default_str();
  cmd->add_option("--loop-loss", a->loss,
                  "Robust loss on loop edges: auto (cauchy for a workspace, none for a file), "
                  "none, huber, cauchy")
      ->capture_default_str();
  cmd->add_option("--max-iterations", a->options.max_iterations, "Levenberg-Marquardt iterations")
      ->capture_default_str();
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->add_flag("-v,--verbose", a->verbose, "Print Ceres's full report");
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
