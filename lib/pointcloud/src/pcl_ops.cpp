#include "headway/pointcloud/pcl_ops.hpp"

#include <stdexcept>

#include "headway/core/plugin.hpp"
#include "plugin_api.hpp"

namespace headway::pointcloud {
namespace {

// Loads the plugin once (thread-safe: a function-local static); throws on every call if none
// of the candidates loads.
const PluginApi& Plugin() {
  static const core::LoadedPlugin loaded = core::LoadPlugin(
      {"libheadway_pcl.so", "HEADWAY_PCL_PLUGIN", HEADWAY_PCL_PLUGIN_BUILD_PATH, kPluginEntryPoint,
       kPluginAbi, "PLY output and PCD files not written by Headway"});
  if (loaded.table == nullptr) throw std::runtime_error(loaded.error);
  return *static_cast<const PluginApi*>(loaded.table);
}

}  // namespace

bool SavePlyBinary(const std::string& file, const ColorCloud& cloud) {
  return Plugin().save_ply(file.c_str(), cloud) == 0;
}

PcdRead ReadPcd(const std::string& file) {
  PcdRead r;
  const char* missing = nullptr;
  const int status = Plugin().read_pcd(file.c_str(), r.cloud, &missing);
  if (status == 0) {
    r.status = PcdStatus::kOk;
  } else if (status == 2) {
    r.status = PcdStatus::kMissingField;
    r.missing_field = missing != nullptr ? missing : "";
  }
  return r;
}

ColorCloud VoxelGridWithPcl(const ColorCloud::ConstPtr& in, float leaf) {
  ColorCloud out;
  if (Plugin().voxel_grid(in, leaf, out) != 0) {
    throw std::runtime_error("PCL's voxel-grid filter failed");
  }
  return out;
}

ColorCloud RemoveStatisticalOutliersWithPcl(const ColorCloud::ConstPtr& in, int mean_k,
                                            double stddev_mul) {
  ColorCloud out;
  if (Plugin().outlier_removal_pcl(in, mean_k, stddev_mul, out) != 0) {
    throw std::runtime_error("PCL's statistical outlier removal failed");
  }
  return out;
}

void LoadPlugin() {
  try {
    Plugin();
  } catch (const std::runtime_error&) {
    // Kept: the first function that needs the plugin throws it.
  }
}

}  // namespace headway::pointcloud
