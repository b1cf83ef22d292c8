#pragma once
// 2D occupancy grids from laser scans at known poses: the log-odds update of the paper's Eq. 25
// with ray tracing, hit/miss log-odds and clamping. Map frame, the grid in its XY plane.

#include <Eigen/Core>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/pose.hpp"
#include "headway/core/scan.hpp"

namespace headway::laser {

struct OccupancyOptions {
  double resolution = 0.05;  // metres per cell
  double prob_hit = 0.7;     // P(occupied | return in the cell)
  double prob_miss = 0.4;    // P(occupied | the beam passed through)
  double clamp_min = 0.12;   // probabilities are kept in [clamp_min, clamp_max]
  double clamp_max = 0.97;
  // Returns farther than this (metres) only clear free space up to it.
  double max_range = 30.0;
  // Beams with no return clear this far (metres): such a beam may have left through a window or
  // an open door, so it says little beyond the first metres (Cartographer's missing-data ray).
  double no_return_range = 5.0;
  double margin = 1.0;  // metres of unknown border around everything observed
  // Cells within this of the body's path (metres) that no beam reached are free: the machine
  // stood there. Keeps the start and goal of a plan inside the map when the laser is mounted
  // ahead of the body origin (0 = off).
  double body_radius = 0.5;

  // Throws nothing; `why` gets the first reason they are invalid.
  bool IsValid(std::string* why) const;
};

template <typename Io>
void Fields(Io& io, OccupancyOptions& o) {
  io.Field("resolution", o.resolution);
  io.Field("prob_hit", o.prob_hit);
  io.Field("prob_miss", o.prob_miss);
  io.Field("clamp_min", o.clamp_min);
  io.Field("clamp_max", o.clamp_max);
  io.Field("max_range", o.max_range);
  io.Field("no_return_range", o.no_return_range);
  io.Field("margin", o.margin);
  io.Field("body_radius", o.body_radius);
}

// A scan in the map plane: the beams' origin, the end points of returns (hits) and the end
// points of beams that only clear (no return, or beyond max_range, cut at max_range).
struct ScanInMap {
  Eigen::Vector2d origin;
  std::vector<Eigen::Vector2d> hits;
  std::vector<Eigen::Vector2d> clears;
};

// The scan at T_map_laser (3D: a tilted laser's beams are projected onto the map plane).
ScanInMap ProjectScan(const core::LaserScan& scan, const core::Pose3& T_map_laser, double max_range,
                      double no_return_range);
ScanInMap ProjectScan(const core::LaserScan& scan, const core::Pose2& T_map_laser, double max_range,
                      double no_return_range);

// Each scan updates a cell at most once (a hit wins over a miss); cells no beam reached stay
// unknown (-1), except those within body_radius of `body_path` (the body origin's positions in
// the map plane), which are free (clamp_min); the others hold the occupancy probability in
// percent (0..100).
core::OccupancyGrid BuildOccupancyGrid(const std::vector<ScanInMap>& scans,
                                       const OccupancyOptions& options = {},
                                       const std::vector<Eigen::Vector2d>& body_path = {});

}  // namespace headway::laser
