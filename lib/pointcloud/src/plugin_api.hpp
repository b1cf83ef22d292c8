#pragma once
// The table of functions libheadway_pcl.so exports (plugin/pcl_plugin.cpp) and pcl_ops.cpp calls.
// Both sides are built from this header in the same build; `abi` catches a stale plugin.

#include "headway/pointcloud/pcl_ops.hpp"

namespace headway::pointcloud {

inline constexpr int kPluginAbi = 3;

struct PluginApi {
  int abi;
  // 0 on success; non-zero when PCL failed or threw.
  int (*save_ply)(const char* file, const ColorCloud& cloud);
  // 0 read, 1 unreadable, 2 a field x, y or z missing (*missing names it).
  int (*read_pcd)(const char* file, ColorCloud& cloud, const char** missing);
  int (*voxel_grid)(const ColorCloud::ConstPtr& in, float leaf, ColorCloud& out);
  int (*outlier_removal_pcl)(const ColorCloud::ConstPtr& in, int mean_k, double stddev_mul,
                             ColorCloud& out);
};

}  // namespace headway::pointcloud

// The plugin's one exported symbol.
extern "C" const headway::pointcloud::PluginApi* headway_pcl_plugin_api();
inline constexpr const char* kPluginEntryPoint = "headway_pcl_plugin_api";
