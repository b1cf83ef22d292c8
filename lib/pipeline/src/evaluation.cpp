#include "headway/pipeline/evaluation.hpp"

#include <optional>
#include <stdexcept>

#include "headway/eval/plot.hpp"
#include "headway/eval/relations.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/trajectory_io.hpp"

namespace headway::pipeline {

EvaluateReport Evaluate(const EvaluateRequest& request) {
  eval::RpeOptions rpe = request.rpe;
  rpe.offset = request.ate.offset;
  rpe.scale = request.ate.scale;
  std::optional<core::Trajectory> gt;
  if (!request.groundtruth.empty()) gt = io::ReadTumTrajectory(request.groundtruth);
  const core::Trajectory est = io::ReadTumTrajectory(request.estimate);
  if (est.empty()) {
    throw std::invalid_argument(request.estimate.string() + ": the estimate has no poses");
  }
  EvaluateReport out;
  eval::EvaluationReport& report = out.figures;
  report.rpe_options = rpe;
  if (gt) {
    if (gt->empty()) {
      throw std::invalid_argument(request.groundtruth.string() + ": the ground truth has no poses");
    }
    report.ate = eval::ComputeAte(*gt, est, request.ate);
    try {
      report.rpe = eval::ComputeRpe(*gt, est, rpe);
    } catch (const std::invalid_argument& e) {
      // A trajectory shorter than the RPE delta still has an ATE and drift.
      out.no_rpe = e.what();
    }
    eval::DriftOptions drift = request.drift;
    drift.scale = report.ate->alignment.scale;
    report.drift = eval::ComputeDrift(*gt, est, report.ate->pairs, drift);
  }
  if (!request.relations.empty()) {
    eval::RelationOptions options;
    options.max_difference = request.ate.max_difference;
    report.relations = eval::EvaluateRelations(est, io::ReadRelations(request.relations), options);
  }
  if (!request.plot.empty()) {
    if (!report.ate) throw std::invalid_argument("the ATE plot needs the ground truth");
    eval::PlotOptions plot;
    plot.title = "ATE RMSE " + std::to_string(report.ate->error.rmse) + " m";
    io::WriteBytesAtomically(request.plot,
                             io::EncodePicture(eval::RenderAtePlot(*gt, est, *report.ate, plot)));
  }
  if (!request.json.empty()) {
    const std::string json = eval::ToJson(report);
    io::WriteAtomically(request.json, [&](std::ostream& o) { o << json; });
  }
  return out;
}

}  // namespace headway::pipeline
