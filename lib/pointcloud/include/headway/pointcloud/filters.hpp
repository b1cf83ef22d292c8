#pragma once
// Point-cloud filters computed in Headway itself (no PCL library loaded): the same points, in the
// same order and to the bit, as PCL's filters of the same name (tests compare them with the
// plugin's PCL calls, pcl_ops.hpp).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace headway::pointcloud {

// Coloured points in metres, in whatever frame the caller keeps them (the map frame between
// stages).
using ColorCloud = pcl::PointCloud<pcl::PointXYZRGB>;

// pcl::VoxelGrid<PointXYZRGB> (PCL 1.13, every field averaged): one point per occupied cube of
// side `leaf` (m), at the centroid of its points' positions and colours, voxels in PCL's order (z
// index, then y, then x) and each voxel's sums in PCL's order. Voxels are indexed with 32 bits
// as PCL does: a cloud whose bounding box spans 2^31 voxels or more throws std::length_error
// (PCL would return the cloud unfiltered), so the caller keeps it under that. Points with a
// non-finite coordinate are dropped unless the cloud says it is dense.
ColorCloud VoxelGrid(const ColorCloud& in, float leaf);

// pcl::StatisticalOutlierRemoval's rule: drops a point whose mean distance to its `mean_k`
// nearest neighbours exceeds the cloud's mean of that distance by `stddev_mul` standard
// deviations. The neighbours are searched on a grid of cells on every core (up to 8), not in
// PCL's k-d tree, with the same distances to the bit; the points kept, and their order, are
// PCL's.
// The cloud is taken by value and returned compacted (move a cloud in that is not needed after).
ColorCloud RemoveStatisticalOutliers(ColorCloud in, int mean_k, double stddev_mul);

}  // namespace headway::pointcloud
