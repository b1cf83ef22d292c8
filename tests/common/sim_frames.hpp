#pragma once
// A simulated recording rendered into memory: the stages' inputs without any file, for unit
// tests that run a stage on in-memory data.

#include "headway/core/rgbd_frames.hpp"
#include "headway/sim/options.hpp"
#include "headway/sim/simulate.hpp"

namespace headway::testing {

struct SimulatedFrames {
  sim::Recording recording;  // truth, odometry, scans, camera
  core::RgbdImages frames;   // the rendered colour and depth, frame k at recording.stamps[k]
};

SimulatedFrames RenderInMemory(const sim::SimOptions& options);

}  // namespace headway::testing
