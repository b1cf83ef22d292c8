#pragma once
// `headway run`: every stage in order on one sequence into one workspace, each called directly,
// skipping the stages whose inputs and options have not changed; then report.json and
// report.html (pipeline/report.hpp).

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "headway/core/progress.hpp"

namespace headway::pipeline {

// The stages in their order, and those a run config may hold a section for.
const std::vector<std::string>& RunStages();
const std::vector<std::string>& RunSections();

struct RunRequest {
  std::filesystem::path sequence, workspace;
  std::filesystem::path config;      // one YAML file, a section a stage; optional
  std::filesystem::path vocabulary;  // for loopclose
  std::string from = "extract", to = "evaluate";
  std::optional<Eigen::Vector3d> start, goal;  // plan; default the first and last keyframe
  bool force = false;                          // run every stage even when up to date
  // Decoded depth images kept for the stages after the first to read them (io::RunCache), in
  // MiB; 0: each stage decodes its own. 1024 MiB hold the depth of 1747 640x480 frames (58 s
  // at 30 Hz) and save two decodes of 3 ms per frame; longer recordings keep their first frames.
  std::size_t depth_cache_mb = 1024;
};

struct StageResult {
  std::string name;
  std::string status;   // ran, skipped, not applicable, failed, no path
  std::string message;  // why (up to date, no laser.txt, the error, a warning)
  double seconds = 0.0;
  double peak_rss_mb = 0.0;  // the process's peak resident memory after the stage
};

// What the caller hears while a run goes (the command prints it; all optional).
struct RunObserver {
  virtual ~RunObserver() = default;
  virtual void Starting(std::size_t /*index*/, std::size_t /*count*/, const std::string&) {}
  // Progress of the stage just started; the function is dropped when the stage ends.
  virtual core::ProgressFn Progress(const std::string& /*stage*/) { return {}; }
  virtual void Finished(std::size_t /*index*/, std::size_t /*count*/, const StageResult&) {}
};

struct RunReport {
  std::filesystem::path sequence, workspace;  // resolved (canonical)
  std::vector<StageResult> stages;
  double seconds = 0.0;
  bool failed = false;               // some stage failed (its message says why)
  double depth_cache_mb = 0.0;       // what the depth cache held at the end
  std::size_t depth_cache_hits = 0;  // depth images served without decoding
};

// The whole config is loaded before the first stage, so a bad section fails at once naming the
// user's file. A failed stage stops the run unless later stages do not need it (pose, plan,
// evaluate). Writes report.json and report.html at the end.
RunReport Run(const RunRequest& request, RunObserver& observer);

}  // namespace headway::pipeline
