#pragma once
// The 3D map stage on a workspace: cloud.pcd, map.bt, octree_grid.pgm/.yaml, octree_top.png
// and octree_summary.txt from the depth frames at the workspace's camera poses.

#include <filesystem>

#include "headway/core/grid.hpp"
#include "headway/core/progress.hpp"
#include "headway/octree/octree_map.hpp"

namespace headway::io {
class RunCache;
}

namespace headway::pipeline {

struct OctreeRequest {
  std::filesystem::path workspace;
  std::filesystem::path poses;  // camera poses, TUM; empty: the workspace's (DefaultPosesFile)
  bool ply = false;             // also cloud.ply
  octree::OctreeOptions options;
  io::RunCache* cache = nullptr;  // optional, as in frontend.hpp
};

struct OctreeReport {
  octree::OctreeStats stats;
  int grid_width = 0, grid_height = 0;  // cells of octree_grid
};

OctreeReport Octree(const OctreeRequest& request, const core::ProgressFn& progress = {});

}  // namespace headway::pipeline
