#pragma once
// An estimated trajectory scored against the ground truth (and relations): the figures, and
// optionally the ATE plot and the JSON document.

#include <filesystem>
#include <string>

#include "headway/eval/ate.hpp"
#include "headway/eval/drift.hpp"
#include "headway/eval/report.hpp"
#include "headway/eval/rpe.hpp"

namespace headway::pipeline {

struct EvaluateRequest {
  std::filesystem::path groundtruth;  // TUM; optional when `relations` is given
  std::filesystem::path estimate;     // TUM
  std::filesystem::path relations;    // relations file, optional
  std::filesystem::path plot;         // ATE plot (PNG) to write, optional; needs the groundtruth
  std::filesystem::path json;         // the report as JSON to write, optional
  eval::AteOptions ate;
  eval::RpeOptions rpe;  // its offset and scale are the ATE's
  eval::DriftOptions drift;
};

struct EvaluateReport {
  eval::EvaluationReport figures;
  std::string no_rpe;  // why there is no RPE (a trajectory shorter than the delta), else empty
};

// Empty trajectories are std::invalid_argument naming the file.
EvaluateReport Evaluate(const EvaluateRequest& request);

}  // namespace headway::pipeline
