#pragma once
// report.json and report.html of a run: the stages, the stages' summaries, the evaluation and
// the pictures (inline, so the page stands alone).

#include "headway/pipeline/run.hpp"

namespace headway::pipeline {

void WriteRunReports(const RunReport& run);

}  // namespace headway::pipeline
