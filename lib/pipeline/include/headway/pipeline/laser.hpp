#pragma once
// The laser stage on a workspace, a sequence, laser.txt or a CARMEN log: the occupancy grid at
// known poses (the camera's, the log's) or by laser SLAM, and the composite laser + vision map.

#include <filesystem>
#include <optional>
#include <string>

#include "headway/core/grid.hpp"
#include "headway/core/progress.hpp"
#include "headway/laser/grid_options.hpp"
#include "headway/laser/slam.hpp"

namespace headway::pipeline {

struct GridRequest {
  std::filesystem::path input;  // workspace, sequence folder, laser.txt or CARMEN log (.gz)
  std::filesystem::path out;    // empty: the input when it is a workspace
  std::filesystem::path poses;  // camera poses; default for a workspace: DefaultPosesFile
  std::filesystem::path odom;   // SLAM prior, TUM T_odom_body; default: the sequence's odom.txt
  bool log_poses = false;       // map at the log's own poses
  bool slam = false;            // SLAM even when camera poses exist
  bool no_odometry = false;     // SLAM without a prior
  bool noisy_odometry = false;  // SLAM benchmark: the log's poses with options.noise as prior
  laser::GridOptions options;
};

struct GridReport {
  std::string mode;  // which poses: camera, log, or laser SLAM and its prior
  std::string note;  // why the stamps were renumbered, when they were
  std::size_t scans = 0;
  core::OccupancyGrid grid;
  std::optional<laser::SlamStats> slam;
  double seconds = 0.0;
};

// grid.yaml/.pgm, grid_summary.txt; with SLAM laser_trajectory.txt and laser_graph.g2o; with
// the log's poses log_poses.txt; with camera poses and a cloud, composite.png. `progress` hears
// of the SLAM's scans.
GridReport Grid(const GridRequest& request, const core::ProgressFn& progress = {});

}  // namespace headway::pipeline
