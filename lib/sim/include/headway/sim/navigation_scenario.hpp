#pragma once
// Navigation scenarios for the local planner with exact geometry: a roadway of random width and
// gentle S-bend cut in rock, a start and a goal on its midline, and the obstacles a roadheader
// meets (a parked shuttle car against a wall, a shuttle car driving towards the machine, a
// person crossing, a pallet left in the roadway). Seeded; the same seed gives the same scenario.
//
// Map frame, metres, seconds. The roadway runs along +Y from y = 0 to y = length, its midline at
// x = bend * sin(2 pi y / length). Poses (x, y, body yaw), yaw 0 = heading +Y.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/roadway.hpp"

namespace headway::sim {

struct NavigationScenarioOptions {
  double length_min = 30.0, length_max = 45.0;  // metres of roadway
  double width_min = 4.5, width_max = 6.0;      // metres between the walls
  double bend_max = 1.5;                        // metres: largest midline offset of the S-bend
  double machine_speed = 0.5;                   // m/s: when the machine can be where (for times)
  double resolution = 0.05;                     // metres per map cell
};

struct NavigationScenario {
  std::string name;  // e.g. "s7 w5.2 l38 car+person"
  core::OccupancyGrid map;
  std::vector<core::Obstacle> obstacles;
  Eigen::Vector3d start{0, 0, 0}, goal{0, 0, 0};
  double width = 0.0, length = 0.0;  // metres
};

// Scenario `index` of the family drawn from `seed` (index picks the obstacle mix in turn:
// static only, moving only, both).
NavigationScenario MakeNavigationScenario(const NavigationScenarioOptions& options,
                                          std::uint64_t seed, int index);

}  // namespace headway::sim
