#pragma once
// `headway simulate` as a sequence folder: the simulator's recording and frames written in the
// TUM layout (docs/formats.md, "simulate output").

#include <filesystem>

#include "headway/core/progress.hpp"
#include "headway/sim/options.hpp"

namespace headway::pipeline {

struct SimulationSummary {
  std::size_t frames = 0;       // RGB-D frames
  std::size_t scans = 0;        // laser scans
  double duration = 0.0;        // seconds of simulated time
  double path_length = 0.0;     // metres the body travelled
  std::size_t triangles = 0;    // scene size
  double render_seconds = 0.0;  // wall time spent rendering and writing images
  double frames_per_second = 0.0;
  int threads = 1;
};

// Writes the whole sequence to `out` (through a temporary folder renamed at the end, so `out`
// is complete or untouched). `out` must not exist or be a folder this function wrote before.
// Throws std::invalid_argument for invalid options, std::runtime_error for I/O failures.
// `progress` hears of each frame rendered (from the worker threads).
SimulationSummary Simulate(const sim::SimOptions& options, const std::filesystem::path& out,
                           const core::ProgressFn& progress = {});

}  // namespace headway::pipeline
