#pragma once
// The 3D maps between stages: coloured point clouds (PCD, PLY on request) and OctoMap octrees
// (.bt). Writers are atomic (a temporary name renamed when complete); readers throw DataError
// naming the file.

#include <octomap/OcTree.h>

#include <filesystem>
#include <memory>

#include "headway/pointcloud/pcl_ops.hpp"

namespace headway::io {

using ColorCloud = pointcloud::ColorCloud;

// PCD, binary compressed (DESIGN.md: `PointXYZRGB` in the map frame).
void WritePointCloudPcd(const std::filesystem::path& file, const ColorCloud& cloud);
// Binary little-endian PLY with colour (for CloudCompare, MeshLab).
void WritePointCloudPly(const std::filesystem::path& file, const ColorCloud& cloud);
ColorCloud ReadPointCloudPcd(const std::filesystem::path& file);

// OctoMap binary (.bt): maximum-likelihood occupancy, what octovis and bt2vrml read.
void WriteOctree(const std::filesystem::path& file, const octomap::OcTree& tree);
std::unique_ptr<octomap::OcTree> ReadOctree(const std::filesystem::path& file);

}  // namespace headway::io
