#pragma once
// Floor plans of the places a 2D laser SLAM finds hardest, with a path driven through them, for
// `headway simulate --floor-plan` (then SimulateScansInMap gives scans with exact truth):
// - corridor: one straight corridor with smooth walls and only sparse niches (doors), driven
//   back and forth; along its length a scan constrains nothing between niches;
// - ring: a square ring of four long corridors, driven round several times (loop closure after a
//   long drift);
// - branches: a corridor that splits into two identical parallel branches and joins again,
//   driven out through one and back through the other (a loop may take one branch for the other).
// Frames: the map frame; metres. The rock around the corridors is occupied (100), the corridors
// free (0).

#include <cstdint>
#include <string>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/trajectory.hpp"

namespace headway::sim {

struct FloorPlanOptions {
  std::string layout = "corridor";  // corridor, ring or branches
  double length = 160.0;            // metres: the corridor; each side of the ring; each branch
  double width = 3.0;               // metres between a corridor's walls
  // Niches cut into the walls (door recesses, refuges), alternating sides, their spacing drawn
  // uniformly between these (metres).
  double niche_spacing_min = 20.0, niche_spacing_max = 40.0;
  double niche_width = 1.2, niche_depth = 0.5;  // metres
  int passes = 3;            // corridor: there and back this many times; ring and branches: laps
  double step = 0.25;        // metres between scans along the path
  double turn_step = 0.1;    // radians between scans when turning on the spot
  double speed = 1.0;        // metres per second (the stamps)
  double resolution = 0.05;  // metres per map cell
  std::uint64_t seed = 1;    // niche places

  bool IsValid(std::string* why) const;
};

struct FloorPlan {
  core::OccupancyGrid map;
  core::Trajectory path;  // T_map_laser at each scan, stamped at `speed`
};

// Throws std::invalid_argument for invalid options.
FloorPlan MakeFloorPlan(const FloorPlanOptions& options);

std::vector<std::string> FloorPlanLayouts();

// The defaults of a layout: corridor 160 m driven there and back three times; ring of four 60 m
// sides, two laps; branches of 60 m, two laps. Throws std::invalid_argument for another name.
FloorPlanOptions FloorPlanPreset(const std::string& layout);

template <typename Io>
void Fields(Io& io, FloorPlanOptions& o) {
  io.Section("floor_plan");
  io.Field("layout", o.layout);
  io.Field("length", o.length);
  io.Field("width", o.width);
  io.Field("niche_spacing_min", o.niche_spacing_min);
  io.Field("niche_spacing_max", o.niche_spacing_max);
  io.Field("niche_width", o.niche_width);
  io.Field("niche_depth", o.niche_depth);
  io.Field("passes", o.passes);
  io.Field("step", o.step);
  io.Field("turn_step", o.turn_step);
  io.Field("speed", o.speed);
  io.Field("resolution", o.resolution);
  io.Field("seed", o.seed);
  io.EndSection();
}

}  // namespace headway::sim
