#pragma once
// Local planning with a timed elastic band (Rösmann et al. 2012, ROS teb_local_planner) optimised
// with Ceres: poses and time intervals along the global path; soft terms for time, following the
// path, clearance from obstacles (the footprint's outline against the distance to lethal cells),
// velocity and acceleration limits and the non-holonomic kinematics of a tracked vehicle.
// `LocalPlanner` is the receding-horizon controller (one command per control period);
// closed_loop.hpp drives it through a simulation in which obstacles appear and move.
//
// Poses are (x, y, yaw), map frame, yaw the body yaw of DESIGN.md (0 = heading +Y).

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/roadway.hpp"
#include "headway/navigation/costmap.hpp"

namespace headway::navigation {

struct LocalPlannerOptions {
  double max_velocity = 0.5;            // m/s forward
  double max_velocity_backwards = 0.1;  // m/s
  // rad/s: the default roadheader's ends lie 4.7 m from its centre, so 0.1 rad/s moves them at
  // 0.47 m/s, no faster than max_velocity (a tracked machine turns on the spot slowly).
  double max_angular_velocity = 0.1;
  double max_acceleration = 0.2;          // m/s^2
  double max_angular_acceleration = 0.1;  // rad/s^2 (0.47 m/s^2 at the machine's ends)
  double min_clearance = 0.3;             // metres between the footprint and any lethal cell
  double clearance_margin = 0.3;          // the optimiser keeps this much beyond min_clearance
  double horizon = 10.0;                  // metres of global path in the band
  double dt_ref = 0.5;                    // seconds between band poses at the start
  double control_period = 0.2;            // seconds between replans (5 Hz)
  double goal_tolerance = 0.3;            // metres from the goal position that count as arrived
  int iterations = 15;                    // Ceres iterations per replan
  double max_time = 1200.0;               // seconds of simulation before giving up
  double stall_time = 60.0;  // ... or when the goal got no nearer for this long (blocked)
  // Stopped this long with no progress: the global path is planned again from where the machine
  // stands, on the cost map with the obstacles present then (5 s: a walking person clears a
  // 2.5 m wide machine's path in about 3 s).
  double replan_wait = 5.0;
  // Metres reversed when replanning did not help (a quarter of the default machine's length:
  // room to swing its ends away from a wall or an obstacle).
  double backup_distance = 2.0;
  // The closed-loop simulation: moving obstacles (people, vehicles) stop this far from the
  // machine, and an obstacle appears only where it is at least this far from it (metres).
  double agent_standoff = 0.5;
  // Weights (teb_local_planner's names).
  double weight_optimal_time = 1.0;
  double weight_via_point = 0.5;
  double weight_obstacle = 50.0;
  double weight_max_velocity = 100.0;
  double weight_acceleration = 50.0;
  double weight_kinematics_nh = 1000.0;
  double weight_kinematics_forward = 100.0;

  // Throws nothing; `why` gets the first reason they are invalid.
  bool IsValid(std::string* why) const;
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
  io.Field("replan_wait", o.replan_wait);
  io.Field("backup_distance", o.backup_distance);
  io.Field("agent_standoff", o.agent_standoff);
  io.Field("weight_optimal_time", o.weight_optimal_time);
  io.Field("weight_via_point", o.weight_via_point);
  io.Field("weight_obstacle", o.weight_obstacle);
  io.Field("weight_max_velocity", o.weight_max_velocity);
  io.Field("weight_acceleration", o.weight_acceleration);
  io.Field("weight_kinematics_nh", o.weight_kinematics_nh);
  io.Field("weight_kinematics_forward", o.weight_kinematics_forward);
  io.EndSection();
}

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

// The receding-horizon controller: every control period, the band is re-initialised along the
// global path ahead (warm-started from the previous band), optimised against the clearance field
// predicted for the period's end, and its first segment commanded within the velocity and
// acceleration limits. A command that would not leave room to brake to a stop with min_clearance
// (checked on the same field) is slowed, down to full braking.
class LocalPlanner {
 public:
  LocalPlanner(std::vector<Eigen::Vector3d> global_path, std::vector<Eigen::Vector2d> footprint,
               const LocalPlannerOptions& options);

  struct Command {
    double v = 0.0, omega = 0.0;  // m/s (forward along body Y), rad/s
    double band_ms = 0.0;         // wall time of the band's optimisation
  };
  // `pose` (x, y, body yaw), current speeds; `field_next` predicted one control period ahead.
  Command Plan(const Eigen::Vector3d& pose, double v, double omega,
               const ClearanceField& field_next);

  // The pose after one control period at (v, omega) (arc, mid-point heading).
  Eigen::Vector3d Advance(const Eigen::Vector3d& pose, double v, double omega) const;
  // (v, omega) moved towards (v_want, omega_want) by one period of the acceleration limits,
  // within the velocity limits; Brake: towards (0, 0).
  std::pair<double, double> Toward(double v_want, double omega_want, double v, double omega) const;
  std::pair<double, double> Brake(double v, double omega) const { return Toward(0, 0, v, omega); }

  // A new global path (after a replan): the band restarts from it.
  void SetGlobalPath(std::vector<Eigen::Vector3d> global_path);
  const std::vector<Eigen::Vector3d>& global_path() const { return path_; }
  const Band& band() const { return band_; }

 private:
  Band InitialBand(const Eigen::Vector3d& pose);
  double Limit(double want, double now, double lo, double hi, double acc) const;

  std::vector<Eigen::Vector3d> path_;
  std::vector<Eigen::Vector2d> footprint_;
  LocalPlannerOptions o_;
  std::size_t progress_ = 0;  // nearest global path index so far
  Band band_;                 // the last optimised band
};

}  // namespace headway::navigation
