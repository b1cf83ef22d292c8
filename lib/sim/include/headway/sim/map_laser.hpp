#pragma once
// Laser scans ray-cast in an occupancy map along a trajectory: a laser log with exact truth in a
// floor plan, or in the map of a real log built at its reference poses (`headway simulate
// --laser-map`). The scene is the map: a beam ends at the first occupied cell's boundary.

#include <cstdint>
#include <string>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/scan.hpp"
#include "headway/core/trajectory.hpp"

namespace headway::sim {

struct MapLaserOptions {
  int beams = 181;              // readings per scan
  double fov = 180.0;           // degrees, centred on the laser's x axis, first beam on the right
  double max_range = 50.0;      // metres; a beam that hits nothing nearer reads as no return
  double min_range = 0.05;      // metres; nearer cells do not stop a beam
  double noise = 0.01;          // metres, standard deviation of the Gaussian range noise
  double dropout = 0.0;         // fraction of returns lost at random (read as no return)
  int occupied = 65;            // occupancy (0..100) from which a cell stops a beam
  bool unknown_blocks = false;  // unknown cells stop a beam too (else they are free space)
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

// One scan per trajectory pose (T_map_laser; only x, y and the heading are used), stamped as the
// pose, with `pose` and `odometry` set to the exact planar pose. The noise of scan k depends only
// on the seed and k. Throws std::invalid_argument for invalid options or an empty map.
std::vector<core::LaserScan> SimulateScansInMap(const core::OccupancyGrid& map,
                                                const core::Trajectory& laser_poses,
                                                const MapLaserOptions& options);

// Names every option once, for loading (io::ConfigReader) and dumping (io::ConfigWriter).
template <typename Io>
void Fields(Io& io, MapLaserOptions& o) {
  io.Section("map_laser");
  io.Field("beams", o.beams);
  io.Field("fov", o.fov);
  io.Field("max_range", o.max_range);
  io.Field("min_range", o.min_range);
  io.Field("noise", o.noise);
  io.Field("dropout", o.dropout);
  io.Field("occupied", o.occupied);
  io.Field("unknown_blocks", o.unknown_blocks);
  io.Field("seed", o.seed);
  io.EndSection();
}

}  // namespace headway::sim
