#pragma once
// Navigation on a workspace: the cost map from a grid, and the global and local plans on it.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/navigation/closed_loop.hpp"
#include "headway/navigation/costmap.hpp"
#include "headway/navigation/global_planner.hpp"

namespace headway::pipeline {

struct CostmapRequest {
  std::filesystem::path grid;       // map_server YAML
  std::filesystem::path out;        // folder; a workspace records the stage
  std::filesystem::path obstacles;  // obstacles.yaml, optional
  double time = 0.0;                // seconds: the obstacles present at this time
  navigation::CostmapOptions options;
};

// costmap.yaml/.pgm (raw costs) and costmap.png; returns the costs.
core::CostGrid Costmap(const CostmapRequest& request);

struct PlanOptions {
  navigation::GlobalPlannerOptions global;
  navigation::LocalPlannerOptions local;
  bool run_local = true;
};

template <typename Io>
void Fields(Io& io, PlanOptions& o) {
  io.Section("plan");
  io.Field("run_local", o.run_local);
  navigation::Fields(io, o.global);
  navigation::Fields(io, o.local);
  io.EndSection();
}

struct PlanRequest {
  std::filesystem::path costmap;               // raw cost map (costmap.yaml)
  std::filesystem::path out;                   // folder; a workspace gives the defaults below
  std::optional<Eigen::Vector3d> start, goal;  // x, y, body yaw; default: a workspace's first
                                               // and last keyframe
  std::filesystem::path obstacles;             // default: a workspace's sequence's
  std::optional<std::vector<Eigen::Vector2d>> footprint;  // body frame; default: the cost map's
  PlanOptions options;
};

struct PlanReport {
  double length = 0.0;          // metres of the global path
  double global_seconds = 0.0;  // the global planner's time
  navigation::GridPath cells;   // the global planner's result
  navigation::LocalRun local;   // when options.run_local
};

// path.txt, plan.png, plan_summary.txt and, with the local planner, local_path.txt. No route
// is an io::DataError naming the cost map ("no path ...").
PlanReport Plan(const PlanRequest& request);

}  // namespace headway::pipeline
