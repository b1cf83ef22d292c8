#pragma once
// The visual front end's stages on a workspace (docs/formats.md): each reads the files the
// stages before it wrote, calls the stage, writes its outputs (atomically) and records itself
// in the manifest. Errors in the inputs are io::DataError naming the file.

#include <filesystem>
#include <string>

#include "headway/core/progress.hpp"
#include "headway/features/extract.hpp"
#include "headway/features/match.hpp"
#include "headway/loopclose/loopclose.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::io {
class RunCache;
}

namespace headway::pipeline {

// `cache` (optional, all stages): decoded depth images, features and matches shared with the
// stages before and after, as `run` does (io/run_cache.hpp); the outputs are the same without it.

struct ExtractReport {
  features::ExtractResult result;
  std::string camera_source;        // where the camera came from (camera.yaml, a TUM preset)
  std::string color_focal_summary;  // the colour-focal check's line, empty when not run
};
// `extract SEQ --out WS`: features.hwf, and the workspace's manifest (sequence, camera).
ExtractReport Extract(const std::filesystem::path& sequence, const std::filesystem::path& workspace,
                      const features::ExtractOptions& options,
                      const core::ProgressFn& progress = {}, io::RunCache* cache = nullptr);

struct MatchReport {
  std::size_t frames = 0, pairs = 0, matches = 0;
  double seconds = 0.0;
};
// `match WS`: matches.hwm from features.hwf.
MatchReport Match(const std::filesystem::path& workspace, const features::MatchOptions& options,
                  const core::ProgressFn& progress = {}, io::RunCache* cache = nullptr);

struct OdometryReport {
  odometry::OdometryResult result;
  double read_seconds = 0.0;  // reading and checking features and matches
};
// `odometry WS`: odometry.txt, keyframes.txt, graph.g2o, odometry_summary.txt.
OdometryReport Odometry(const std::filesystem::path& workspace,
                        const odometry::OdometryOptions& options,
                        const core::ProgressFn& progress = {}, io::RunCache* cache = nullptr);

struct LoopcloseReport {
  loopclose::LoopResult result;
  std::size_t keyframes = 0;
};
// `loopclose WS`: loops.g2o (graph.g2o with the loops) and loops.txt.
LoopcloseReport Loopclose(const std::filesystem::path& workspace,
                          const std::filesystem::path& vocabulary,
                          const loopclose::LoopOptions& options,
                          const core::ProgressFn& progress = {}, io::RunCache* cache = nullptr);

}  // namespace headway::pipeline
