#pragma once
// PCL's point-cloud file formats and filters, loaded on first use.
//
// libpcl_io and libpcl_filters, with VTK behind pcl_io, are some 80 shared libraries and 150 000
// symbol relocations: about 0.1 s at every start of a command, even one that never touches a
// point cloud (optimize, grid, plan). They are linked into a plugin, libheadway_pcl.so, which the
// first call here loads with dlopen. It is looked for at $HEADWAY_PCL_PLUGIN, then beside the
// running executable, then where the build tree put it. If none loads, every function here
// throws std::runtime_error naming the places tried.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace headway::pointcloud {

// Loads the plugin now rather than at the first call that needs it (safe beside those calls,
// which wait for it): a command that will need it can load it on a thread of its own while it
// does other work. Throws nothing; a plugin that cannot be loaded is reported by those calls.
void LoadPlugin();

// Coloured points in metres, in whatever frame the caller keeps them (the map frame between
// stages).
using ColorCloud = pcl::PointCloud<pcl::PointXYZRGB>;

// PCD, binary compressed. False when PCL cannot write `file` (PCL refuses an empty cloud).
bool SavePcdBinaryCompressed(const std::string& file, const ColorCloud& cloud);
// Binary little-endian PLY with colour, no camera element. False when PCL cannot write `file`.
bool SavePlyBinary(const std::string& file, const ColorCloud& cloud);

enum class PcdStatus { kOk, kUnreadable, kMissingField };
struct PcdRead {
  PcdStatus status = PcdStatus::kUnreadable;
  std::string missing_field;  // "x", "y" or "z" with kMissingField
  ColorCloud cloud;           // with kOk; empty for a file of zero points
};
// Reads any PCD with fields x y z (rgb optional; points without it are black).
PcdRead ReadPcd(const std::string& file);

// pcl::VoxelGrid: one point per occupied cube of side `leaf` (m), at the centroid of its points'
// positions and colours. PCL indexes voxels with 32 bits: the caller keeps the cloud's bounding
// box under about 1e9 voxels.
ColorCloud VoxelGrid(const ColorCloud::ConstPtr& in, float leaf);

// pcl::StatisticalOutlierRemoval's rule: drops a point whose mean distance to its `mean_k`
// nearest neighbours exceeds the cloud's mean of that distance by `stddev_mul` standard
// deviations. The neighbour searches run on every core, a block of points a FLANN call; the
// points kept, and their order, are PCL's (RemoveStatisticalOutliersWithPcl, one thread, which
// a test compares it with).
ColorCloud RemoveStatisticalOutliers(const ColorCloud::ConstPtr& in, int mean_k, double stddev_mul);
ColorCloud RemoveStatisticalOutliersWithPcl(const ColorCloud::ConstPtr& in, int mean_k,
                                            double stddev_mul);

}  // namespace headway::pointcloud
