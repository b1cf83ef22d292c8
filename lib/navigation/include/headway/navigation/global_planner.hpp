#pragma once
// Global planning on a cost map as ROS global_planner: Dijkstra (or A*) over the 8-connected
// cells whose cost is below the inscribed value, each step costing its length in cells times
// (neutral cost + cost factor x the cost of the cell entered); then shortcut smoothing.
//
// Poses are (x, y, yaw) in the map frame, yaw the body yaw of DESIGN.md (0 = heading +Y).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "headway/core/grid.hpp"

namespace headway::navigation {

struct GlobalPlannerOptions {
  bool astar = false;          // A* with the Euclidean heuristic (same optimal cost)
  double neutral_cost = 50.0;  // per cell of length
  double cost_factor = 0.8;    // times the cell's cost
  bool allow_unknown = false;  // may the path cross unknown (255) cells
  int max_cost = 252;          // highest cell cost a path may enter (< 253: not in collision)
  bool smooth = true;          // shortcut the cell path where the straight line stays as cheap
};

template <typename Io>
void Fields(Io& io, GlobalPlannerOptions& o) {
  io.Section("global");
  io.Field("astar", o.astar);
  io.Field("neutral_cost", o.neutral_cost);
  io.Field("cost_factor", o.cost_factor);
  io.Field("allow_unknown", o.allow_unknown);
  io.Field("max_cost", o.max_cost);
  io.Field("smooth", o.smooth);
  io.EndSection();
}

struct GridPath {
  std::vector<Eigen::Vector2i> cells;  // start to goal
  double cost = 0.0;                   // sum of step costs
  std::size_t expanded = 0;            // cells popped
};

// Optimal cell path, or nullopt when the goal cannot be reached (or is itself blocked). The start
// cell may have any cost (the machine stands there); steps into cells follow the rules above.
std::optional<GridPath> PlanCells(const core::CostGrid& costs, const Eigen::Vector2i& start,
                                  const Eigen::Vector2i& goal, const GlobalPlannerOptions& options);

// The step cost of entering `to` from an adjacent `from`; infinity when not traversable.
double StepCost(const core::CostGrid& costs, const Eigen::Vector2i& from, const Eigen::Vector2i& to,
                const GlobalPlannerOptions& options);

// Map-frame poses along a cell path: shortcut-smoothed (when enabled), resampled every
// `spacing` metres, yaw along the motion (the goal's yaw at the end).
std::vector<Eigen::Vector3d> PathPoses(const core::CostGrid& costs, const GridPath& path,
                                       const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                       const GlobalPlannerOptions& options, double spacing = 0.25);

// Body yaw (0 = heading +Y) of a motion direction, and back.
double YawOfHeading(double heading);
double HeadingOfYaw(double yaw);

}  // namespace headway::navigation
