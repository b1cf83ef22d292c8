#pragma once
// The closed-loop simulation that drives the local planner: a machine with the footprint of the
// cost map options drives from the first to the last pose of a global path while obstacles
// appear, move and vanish. Every executed step is checked with the exact footprint against the
// static lethal cells and the obstacles present (collision.hpp) and is never executed when it
// overlaps one: the machine then brakes, or stops where it stands. The global path is planned
// again when an obstacle comes into view or leaves and when there is no progress for
// replan_wait; after twice that it backs up (backup_distance, reversing straight) and tries
// again; after stall_time without progress it stops and reports `blocked` with the time and
// place. Collision is not an outcome; `reached` and `blocked` are.
//
// Obstacles in the simulation: one comes into view at its `appear` time where the machine can
// still stop short of it (at least agent_standoff + v^2 / 2a + min_clearance away; else later,
// when it is so: nothing appears inside the machine or within its braking distance); a moving
// one (a person, a vehicle) holds still rather than come nearer than agent_standoff.
// The planner sees the obstacles present and predicts each one period ahead at its velocity.
//
// Map frame, metres, seconds; poses (x, y, body yaw), yaw 0 = heading +Y.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/roadway.hpp"
#include "headway/navigation/collision.hpp"
#include "headway/navigation/costmap.hpp"
#include "headway/navigation/global_planner.hpp"
#include "headway/navigation/local_planner.hpp"

namespace headway::navigation {

struct LocalStep {
  double t = 0.0;               // seconds
  Eigen::Vector3d pose;         // x, y, yaw
  double v = 0.0, omega = 0.0;  // m/s (forward along the body Y axis), rad/s
  // Metres, exact: the footprint to the nearest static lethal cell or present obstacle, capped
  // at 2 m (< 0 would be a collision; the executor never lets it happen).
  double clearance = 0.0;
  double band_ms = 0.0;  // wall time of this step's optimisation
};

enum class LocalOutcome { kReached, kBlocked };
const char* OutcomeName(LocalOutcome outcome);  // "reached", "blocked"

struct LocalRun {
  std::vector<LocalStep> steps;
  LocalOutcome outcome = LocalOutcome::kBlocked;
  bool reached = false;
  double blocked_time = 0.0;              // seconds, when blocked: the time it gave up
  Eigen::Vector3d blocked_pose{0, 0, 0};  // ... and where it stood
  int replans = 0;             // global paths planned again (scene changed, or no progress)
  int backups = 0;             // recoveries: reversed backup_distance to try again
  int vetoed_steps = 0;        // planner commands the executor refused (overlap)
  int emergency_stops = 0;     // ... of which even braking overlapped: stopped in place
  int deferred_obstacles = 0;  // obstacles kept from appearing for a while (the machine was there)
  std::vector<Eigen::Vector3d> last_band;  // x, y, yaw of the final band (for pictures)
  // Outlines of the obstacles present at each step (map frame), for pictures and audits.
  std::vector<std::vector<Polygon>> obstacle_outlines;
};

// Figures of a run: the smallest clearance (exact, metres), the largest |v| (m/s), |dv/dt|
// (m/s^2), |omega| (rad/s), and the band's wall time per cycle (ms).
struct LocalRunStats {
  double min_clearance = 0.0, max_velocity = 0.0, max_acceleration = 0.0;
  double max_angular_velocity = 0.0;
  double band_ms_mean = 0.0, band_ms_max = 0.0;
  double seconds = 0.0;  // simulated
};
LocalRunStats Stats(const LocalRun& run, double control_period);

LocalRun RunLocalPlanner(const core::OccupancyGrid& map,
                         const std::vector<core::Obstacle>& obstacles,
                         const std::vector<Eigen::Vector3d>& global_path,
                         const CostmapOptions& costmap, const LocalPlannerOptions& options,
                         const GlobalPlannerOptions& global = {});

}  // namespace headway::navigation
