// headway evaluate: ATE, RPE, drift and the relation metric of an estimated trajectory.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>

#include "commands/commands.hpp"
#include "headway/eval/loops.hpp"
#include "headway/eval/report.hpp"
#include "headway/io/error.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/pipeline/evaluation.hpp"

namespace headway::apps {
namespace {

struct EvaluateArgs {
  std::string gt, est, plot, json, relations, make_relations, loops;
  eval::LoopEvalOptions loop;
  eval::AteOptions ate;
  eval::RpeOptions rpe;
  std::string delta_unit = "seconds";
  eval::DriftOptions drift;
  eval::MakeRelationsOptions make;
  bool quiet = false;
};

// Loops of a workspace (loops.g2o's edges between keyframes that are not consecutive, as
// keyframes.txt lists them) against the ground truth.
void EvaluateWorkspaceLoops(const EvaluateArgs& args) {
  if (args.gt.empty()) throw CLI::RequiredError("--gt (for --loops)");
  const std::filesystem::path ws = args.loops;
  const auto keyframes = io::ReadKeyframes(ws / "keyframes.txt");
  const auto graph = io::ReadPoseGraph3(ws / "loops.g2o").graph;
  std::map<int, std::size_t> order;
  std::vector<double> stamps;
  for (const auto& k : keyframes) {
    order[static_cast<int>(k.frame)] = stamps.size();
    stamps.push_back(k.stamp);
  }
  std::vector<eval::LoopClaim> claims;
  for (const auto& e : graph.edges) {
    const auto a = order.find(e.from), b = order.find(e.to);
    if (a == order.end() || b == order.end()) {
      throw io::DataError(ws / "loops.g2o",
                          "edge " + std::to_string(e.from) + " " + std::to_string(e.to),
                          "names a frame keyframes.txt does not list");
    }
    if (a->second + 1 == b->second || b->second + 1 == a->second) continue;  // odometry edge
    const bool forward = a->second < b->second;
    claims.push_back({stamps[forward ? a->second : b->second],
                      stamps[forward ? b->second : a->second],
                      forward ? e.T_from_to : e.T_from_to.Inverse()});
  }
  const auto r = eval::EvaluateLoops(io::ReadTumTrajectory(args.gt), stamps, claims, args.loop);
  if (args.quiet) return;
  std::printf(
      "loops %zu\nloops.true %zu\nloops.false %zu\nloops.without_groundtruth %zu\n"
      "loops.precision %.4f\nrevisits %zu\nrevisits.recalled %zu\nloops.recall %.4f\n"
      "loops.translation_error.rmse %.4f m\nloops.translation_error.max %.4f m\n"
      "loops.rotation_error.rmse %.4f deg\n",
      r.loops, r.true_loops, r.false_loops, r.unmatched, r.precision, r.revisits, r.recalled,
      r.recall, r.translation_error.rmse, r.translation_error.max, r.rotation_error_deg.rmse);
}

void Run(EvaluateArgs& args) {
  if (!args.loops.empty()) return EvaluateWorkspaceLoops(args);
  if (!eval::ParseDeltaUnit(args.delta_unit, &args.rpe.unit)) {
    throw CLI::ValidationError("--delta-unit", "must be frames, seconds or metres");
  }
  if (args.est.empty() && args.make_relations.empty()) {
    throw CLI::RequiredError("--est (or --make-relations with --gt)");
  }
  if (!args.est.empty() && args.gt.empty() && args.relations.empty()) {
    throw CLI::RequiredError("--gt or --relations");
  }
  if (!args.make_relations.empty() && args.gt.empty()) {
    throw CLI::RequiredError("--gt (the reference for --make-relations)");
  }

  if (!args.make_relations.empty()) {
    const auto relations = eval::MakeRelations(io::ReadTumTrajectory(args.gt), args.make);
    io::WriteRelations(args.make_relations, relations);
    if (!args.quiet) {
      std::cout << "wrote " << relations.size() << " relations to " << args.make_relations << "\n";
    }
    if (args.est.empty()) return;
  }
  if (!args.plot.empty() && args.gt.empty()) throw CLI::RequiredError("--gt (for --plot)");
  const pipeline::EvaluateReport r = pipeline::Evaluate(
      {args.gt, args.est, args.relations, args.plot, args.json, args.ate, args.rpe, args.drift});
  if (args.quiet) return;
  if (!r.no_rpe.empty()) std::cerr << "evaluate: no RPE: " << r.no_rpe << "\n";
  std::cout << eval::ToText(r.figures);
}

}  // namespace

void AddEvaluateCommand(CLI::App& root) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = root.add_subcommand(
      "evaluate",
      "Trajectory errors against ground truth, as TUM's evaluate_ate.py / evaluate_rpe.py "
      "(--fixed_delta), plus KITTI-style drift and the relation metric of Kuemmerle et al.");
  cmd->add_option("--gt", args->gt, "Ground-truth trajectory (TUM format)");
  cmd->add_option("--est", args->est, "Estimated trajectory (TUM format)");
  cmd->add_option("--max-diff", args->ate.max_difference,
                  "Maximum stamp difference for associating poses, seconds")
      ->capture_default_str();
  cmd->add_option("--offset", args->ate.offset, "Time offset added to the estimate's stamps, s")
      ->capture_default_str();
  cmd->add_option("--scale", args->ate.scale, "Fixed scale factor applied to the estimate")
      ->capture_default_str();
  cmd->add_flag("--sim3", args->ate.sim3, "Align with scale (Umeyama), for monocular estimates");
  cmd->add_option("--delta", args->rpe.delta, "RPE delta (in --delta-unit)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--delta-unit", args->delta_unit, "RPE delta unit: frames, seconds or metres")
      ->capture_default_str();
  cmd->add_option("--drift-lengths", args->drift.lengths, "Segment lengths for drift, metres")
      ->capture_default_str()
      ->delimiter(',');
  cmd->add_option("--plot", args->plot, "Write a top-view ATE plot (PNG)");
  cmd->add_option("--json", args->json, "Write the results as JSON");
  cmd->add_option("--relations", args->relations,
                  "Relations file (t1 t2 x y z roll pitch yaw): relation metric of the estimate");
  cmd->add_option("--make-relations", args->make_relations,
                  "Write relations sampled from --gt: consecutive poses and random pairs");
  cmd->add_option("--relations-random", args->make.random_pairs,
                  "Random pairs for --make-relations (0: as many as poses)")
      ->check(NonNegative())
      ->capture_default_str();
  cmd->add_option("--relations-max-dist", args->make.max_distance,
                  "Maximum distance between the poses of a random pair, metres")
      ->capture_default_str();
  cmd->add_option("--seed", args->make.seed, "Seed for --make-relations")
      ->check(NonNegative())
      ->capture_default_str();
  cmd->add_option("--loops", args->loops,
                  "Workspace: precision and recall of loops.g2o's loops against --gt (a loop is "
                  "true within --loop-tolerance of the truth; a revisit is a keyframe within "
                  "--revisit of one seen --min-gap s earlier)");
  cmd->add_option("--loop-tolerance", args->loop.max_translation, "True loop: metres from truth")
      ->capture_default_str();
  cmd->add_option("--revisit", args->loop.revisit_distance, "Revisit: metres between cameras")
      ->capture_default_str();
  cmd->add_option("--min-gap", args->loop.min_gap, "Revisit: seconds between the visits")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  cmd->callback([args]() { Run(*args); });
}

}  // namespace headway::apps
