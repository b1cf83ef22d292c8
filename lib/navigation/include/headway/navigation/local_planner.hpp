#pragma once
// Local planning with a timed elastic band (Rösmann et al. 2012, ROS teb_local_planner) optimised
// with Ceres: poses and time intervals along the global path; soft terms for time, following the
// path, clearance from obstacles (the footprint's outline against the distance to lethal cells),
// velocity and acceleration limits and the non-holonomic kinematics of a tracked vehicle.
// Run in a receding horizon over a simulation in which obstacles appear and move.
//
// Poses are (x, y, yaw), map frame, yaw the body yaw of DESIGN.md (0 = heading +Y).

#include <Eigen/Core>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/roadway.hpp"
#include "headway/navigation/costmap.hpp"

namespace headway::navigation {

struct LocalPlannerOptions {
  double max_velocity = 0.5;              // m/s forward
  double max_velocity_backwards = 0.1;    // m/s
  double max_angular_velocity = 0.3;      // rad/s
  double max_acceleration = 0.2;          // m/s^2
  double max_angular_acceleration = 0.3;  // rad/s^2
  double min_clearance = 0.3;             // metres between the footprint and any lethal cell
  double clearance_margin = 0.3;          // the optimiser keeps this much beyond min_clearance
  double horizon = 10.0;                  // metres of global path in the band
  double dt_ref = 0.5;                    // seconds between band poses at the start
  double control_period = 0.2;            // seconds between replans (5 Hz)
  double goal_tolerance = 0.3;            // metres from the goal position that count as arrived
  int iterations = 15;                    // Ceres iterations per replan
  double max_time = 1200.0;               // seconds of simulation before giving up
  double stall_time = 60.0;  // ... or when the goal got no nearer for this long (blocked)
  // Weights (teb_local_planner's names).
  double weight_optimal_time = 1.0;
  double weight_via_point = 0.5;
  double weight_obstacle = 50.0;
  double weight_max_velocity = 100.0;
  double weight_acceleration = 50.0;
  double weight_kinematics_nh = 1000.0;
  double weight_kinematics_forward = 100.0;
};

template <typename Io>
void Fields(Io& io, LocalPlannerOptions& o) {
  io.Section("local");
  io.Field("max_velocity", o.max_velocity);
  io.Field("max_velocity_backwards", o.max_velocity_backwards);
  io.Field("max_angular_velocity", o.max_angular_velocity);
  io.Field("max_acceleration", o.max_acceleration);
  io.Field("max_angular_acceleration", o.max_angular_acceleration);
  io.Field("min_clearance", o.min_clearance);
  io.Field("clearance_margin", o.clearance_margin);
  io.Field("horizon", o.horizon);
  io.Field("dt_ref", o.dt_ref);
  io.Field("control_period", o.control_period);
  io.Field("goal_tolerance", o.goal_tolerance);
  io.Field("iterations", o.iterations);
  io.Field("max_time", o.max_time);
  io.Field("stall_time", o.stall_time);
  io.Field("weight_optimal_time", o.weight_optimal_time);
  io.Field("weight_via_point", o.weight_via_point);
  io.Field("weight_obstacle", o.weight_obstacle);
  io.Field("weight_max_velocity", o.weight_max_velocity);
  io.Field("weight_acceleration", o.weight_acceleration);
  io.Field("weight_kinematics_nh", o.weight_kinematics_nh);
  io.Field("weight_kinematics_forward", o.weight_kinematics_forward);
  io.EndSection();
}

void Validate(const LocalPlannerOptions& options);

// Distance (metres) from each cell centre to the nearest lethal cell of a cost map.
class ClearanceField {
 public:
  explicit ClearanceField(const core::CostGrid& costs);
  double At(double x, double y) const;  // bilinear, 0 inside lethal cells, capped far away
  const core::Grid2D<float>& grid() const { return field_; }

 private:
  core::Grid2D<float> field_;
};

// Clearance of the footprint (body frame polygon) at a pose: the smallest distance from its
// outline to a lethal cell, negative by the depth of a lethal cell inside it (sampled on the
// outline every 5 cm and an interior lattice every 25 cm, which finds any lethal cell inside).
double FootprintClearance(const ClearanceField& field,
                          const std::vector<Eigen::Vector2d>& footprint,
                          const Eigen::Vector3d& pose);

struct Band {
  std::vector<Eigen::Vector3d> poses;  // x, y, heading (radians, direction of motion)
  std::vector<double> dt;              // seconds between consecutive poses
};

// One TEB optimisation: `band` (start and end poses fixed) bent by the terms above; `v0` the
// current speed. Returns the optimised band.
Band OptimizeBand(const Band& band, const std::vector<Eigen::Vector2d>& via_points,
                  const ClearanceField& field, const std::vector<Eigen::Vector2d>& footprint,
                  double v0, const LocalPlannerOptions& options);

struct LocalStep {
  double t = 0.0;               // seconds
  Eigen::Vector3d pose;         // x, y, yaw
  double v = 0.0, omega = 0.0;  // m/s (forward along the body Y axis), rad/s
  double clearance = 0.0;       // metres, footprint to the nearest lethal cell at this step
  double band_ms = 0.0;         // wall time of this step's optimisation
};

struct LocalRun {
  std::vector<LocalStep> steps;
  bool reached = false;
  std::vector<Eigen::Vector3d> last_band;  // x, y, yaw of the final band (for pictures)
};

// Drives from the first to the last global path pose: every control period the cost map is
// rebuilt with the obstacles present at that time (static layer + obstacles, no inflation: the
// band keeps its own clearance), the band is re-initialised along the global path ahead and
// warm-started from the previous one, optimised, and its first command executed within the
// velocity and acceleration limits; a command that would bring the footprint closer than
// min_clearance is slowed (to a stop if need be).
LocalRun RunLocalPlanner(const core::OccupancyGrid& map,
                         const std::vector<core::Obstacle>& obstacles,
                         const std::vector<Eigen::Vector3d>& global_path,
                         const CostmapOptions& costmap, const LocalPlannerOptions& options);

}  // namespace headway::navigation
