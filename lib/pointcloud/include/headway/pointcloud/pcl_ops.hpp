#pragma once
// PCL's point-cloud file readers and writers, loaded on first use: reading any PCD, writing PLY,
// and PCL's own filters as references for filters.hpp. (A run never needs them: filters.hpp
// filters, and io writes the PCD it makes.)
//
// libpcl_io and libpcl_filters, with VTK behind pcl_io, are some 80 shared libraries and 150 000
// symbol relocations: about 0.1 s at every start of a command, even one that never touches a
// point cloud (optimize, grid, plan). They are linked into a plugin, libheadway_pcl.so, which the
// first call here loads with dlopen. It is looked for at $HEADWAY_PCL_PLUGIN, then beside the
// running executable, then where the build tree put it. If none loads, every function here
// throws std::runtime_error naming the places tried.

#include <string>

#include "headway/pointcloud/filters.hpp"

namespace headway::pointcloud {

// Loads the plugin now rather than at the first call that needs it (safe beside those calls,
// which wait for it): a command that will need it can load it on a thread of its own while it
// does other work. Throws nothing; a plugin that cannot be loaded is reported by those calls.
void LoadPlugin();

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

// PCL's own filters, which filters.hpp computes without PCL: the references its tests compare
// with (pcl::VoxelGrid; pcl::StatisticalOutlierRemoval, one thread).
ColorCloud VoxelGridWithPcl(const ColorCloud::ConstPtr& in, float leaf);
ColorCloud RemoveStatisticalOutliersWithPcl(const ColorCloud::ConstPtr& in, int mean_k,
                                            double stddev_mul);

}  // namespace headway::pointcloud
