#pragma once
// The back end's stages on a workspace or a g2o file: the optimised graph and trajectory, and
// the roadheader's body pose.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "headway/backend/control_fit.hpp"
#include "headway/backend/optimize.hpp"
#include "headway/io/roadway_io.hpp"

namespace headway::pipeline {

struct OptimizeRequest {
  std::filesystem::path input;  // a workspace, or a g2o file
  std::filesystem::path out;    // empty: the workspace (required for a file)
  std::filesystem::path graph;  // in a workspace; empty: loops.g2o, else graph.g2o
  backend::OptimizeOptions options;
  // The options' names as the manifest records them (optimize.weights, .init, .loop_loss).
  std::string weights, init, loss;
};

// Sets request.options from the names: weights full | isotropic, init chordal | file, loss
// auto | none | huber | cauchy (auto: cauchy for a workspace, whose loops were detected and may
// be false; none for a g2o file, whose edges are all trusted). Throws std::invalid_argument
// naming the option for any other value.
void ResolveOptimizeNames(OptimizeRequest& request);

struct OptimizeReport {
  backend::OptimizeSummary summary;
  std::string text;  // optimize_summary.txt
};

// optimized.g2o, optimize_summary.txt and, for a workspace with odometry, trajectory.txt (every
// frame composed onto its keyframe's optimised pose). Writes its outputs even when the solver
// did not converge (summary.converged says so).
OptimizeReport Optimize(const OptimizeRequest& request);

struct BodyPoseRequest {
  std::filesystem::path workspace;
  std::filesystem::path poses;    // empty: DefaultPosesFile
  std::filesystem::path roadway;  // empty: the sequence's roadway.yaml, when it has one
  std::filesystem::path control;  // control points (map and mine), optional
  std::filesystem::path out;      // empty: the workspace
  bool keyframes_only = true;     // else every pose of `poses`
};

struct BodyPoseReport {
  std::vector<io::BodyPoseRow> rows;  // body_pose.csv
  std::filesystem::path poses, roadway;
  bool has_design = false;
  std::optional<backend::ControlFit> fit;
};

// body_pose.csv and, with control points, body_pose_mine.csv and control_fit.txt.
BodyPoseReport BodyPose(const BodyPoseRequest& request);

}  // namespace headway::pipeline
