#pragma once
// ROS map_server map pairs: an image (PGM or any format OpenCV reads) and a YAML file with
// image, resolution, origin [x, y, yaw], negate, occupied_thresh, free_thresh, mode.

#include <filesystem>
#include <string>

#include "headway/core/grid.hpp"

namespace headway::io {

enum class MapMode { kTrinary, kScale, kRaw };

struct MapMetadata {
  std::string image;         // image file name, relative to the YAML's folder
  double resolution = 0.05;  // metres per cell
  double origin_x = 0.0;     // lower-left cell corner, metres
  double origin_y = 0.0;
  double origin_yaw = 0.0;  // radians; Headway reads only axis-aligned maps (0)
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

MapMetadata ReadMapMetadata(const std::filesystem::path& yaml);

// Occupancy as map_server computes it: p = (255 - v) / 255 (v / 255 when negated);
// p > occupied_thresh -> 100, p < free_thresh -> 0, else unknown (-1) in trinary mode or
// 1 + 98 (p - free) / (occ - free) in scale mode; raw mode takes v (255 -> unknown, >100 -> 100).
core::OccupancyGrid ReadOccupancyMap(const std::filesystem::path& yaml);
// A raw-mode map: each cell value is a cost (0..255).
core::CostGrid ReadCostMap(const std::filesystem::path& yaml);

// Writes `<stem>.pgm` beside `yaml` as map_saver does: occupancy >= 65 -> 0, 0..19 -> 254,
// otherwise (unknown or uncertain) 205; trinary mode with thresholds 0.65 / 0.196.
void WriteOccupancyMap(const std::filesystem::path& yaml, const core::OccupancyGrid& grid);
// Writes a raw-mode pair whose pixel values are the costs.
void WriteCostMap(const std::filesystem::path& yaml, const core::CostGrid& grid);

}  // namespace headway::io
