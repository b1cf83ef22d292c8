#pragma once
// What `headway evaluate` computed, as TUM-style text lines and as the JSON document scripts and
// CI read (docs/formats.md, "evaluate --json").

#include <optional>
#include <string>
#include <vector>

#include "headway/eval/ate.hpp"
#include "headway/eval/drift.hpp"
#include "headway/eval/relations.hpp"
#include "headway/eval/rpe.hpp"

namespace headway::eval {

struct EvaluationReport {
  std::optional<AteResult> ate;
  std::optional<RpeResult> rpe;
  RpeOptions rpe_options;
  std::vector<DriftEntry> drift;
  std::optional<RelationResult> relations;
};

// Lines as evaluate_ate.py / evaluate_rpe.py --verbose print them, then drift and relations.
std::string ToText(const EvaluationReport& report);
// {"ate": {...}, "rpe": {...}, "drift": [...], "relations": {...}, "alignment": {...}};
// sections that were not computed are absent. Metres and degrees.
std::string ToJson(const EvaluationReport& report);

}  // namespace headway::eval
