// headway optimize WS | FILE.g2o --out DIR: pose-graph optimisation with Ceres.

#include "headway/backend/optimize.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "headway/pipeline/backend.hpp"

namespace headway::apps {
namespace fs = std::filesystem;
namespace {

struct OptimizeArgs {
  std::string input, out, graph, config;
  backend::OptimizeOptions options;
  std::string weights = "full", init = "chordal", loss = "auto";
  bool dump_config = false, quiet = false, verbose = false;
};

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
  if (!workspace && a.out.empty()) throw CLI::RequiredError("--out (for a plain g2o file)");
  pipeline::OptimizeRequest request{input, a.out, a.graph, a.options, a.weights, a.init, a.loss};
  pipeline::ResolveOptimizeNames(request);
  const pipeline::OptimizeReport r = pipeline::Optimize(request);
  const backend::OptimizeSummary& summary = r.summary;
  if (a.verbose) std::printf("%s\n", summary.full_report.c_str());
  if (!a.quiet) std::printf("%s", r.text.c_str());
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
        io::LoadOptions(file, a->options, a->weights, a->init, a->loss);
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
