#pragma once
// Pictures of maps for people (8-bit BGR images; io::EncodePicture makes PNG bytes): occupancy
// grids, cloud top views over a grid (the composite laser + vision map), cost maps with paths. Map
// frame, top view, +Y up the image.

#include <Eigen/Core>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/pointcloud/filters.hpp"

namespace headway::render {

// The grid as map_saver's grey levels (occupied black, free white, unknown grey), one pixel a
// cell, first row = largest y.
cv::Mat RenderOccupancy(const core::OccupancyGrid& grid);

struct TopViewOptions {
  double pixel = 0.02;                                      // metres per pixel
  double z_min = -std::numeric_limits<double>::infinity();  // map Z band of the points drawn
  double z_max = std::numeric_limits<double>::infinity();
  int max_size = 4000;  // pixels along the longer side; the pixel grows to fit
};

// Cloud points in the band drawn in their colours from above (the highest on top), over the
// grid when one is given (drawn in light grey levels); the image covers both.
cv::Mat RenderCloudTopView(const pointcloud::ColorCloud& cloud, const core::OccupancyGrid* grid,
                           const TopViewOptions& options = {});

struct Footprint {
  Eigen::Vector3d pose;                  // x, y, yaw of the body, map frame
  std::vector<Eigen::Vector2d> polygon;  // body frame, metres
};

struct CostImageLayers {
  std::vector<Eigen::Vector2d> global_path;             // red
  std::vector<Eigen::Vector2d> local_path;              // blue
  std::vector<Footprint> footprints;                    // blue outlines along the local path
  std::vector<std::vector<Eigen::Vector2d>> obstacles;  // map-frame polygons, magenta
  int scale = 2;                                        // pixels per cell
};

// Cost map colour-mapped (free white, inflation yellow to red, inscribed purple, lethal black,
// unknown grey) with the layers drawn over it.
cv::Mat RenderCostmap(const core::CostGrid& costs, const CostImageLayers& layers = {});

}  // namespace headway::render
