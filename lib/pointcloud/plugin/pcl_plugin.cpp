// libheadway_pcl.so: the PCL calls behind pointcloud/pcl_ops.hpp, in a plugin loaded on demand.
// Nothing may throw across the plugin boundary: every entry returns a status.

#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "plugin_api.hpp"

namespace headway::pointcloud {
namespace {

int SavePly(const char* file, const ColorCloud& cloud) {
  try {
    pcl::PLYWriter writer;
    return writer.write(file, cloud, /*binary=*/true, /*use_camera=*/false) == 0 ? 0 : 1;
  } catch (...) {
    return 1;
  }
}

int ReadPcd(const char* file, ColorCloud& cloud, const char** missing) {
  try {
    // Through PCL's untyped cloud: its typed conversion indexes element 0 of an empty cloud
    // (undefined behaviour UBSan reports), so an empty file stops before it.
    pcl::PCLPointCloud2 blob;
    pcl::PCDReader reader;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    if (reader.read(file, blob, origin, orientation, version) != 0) return 1;
    for (const char* name : {"x", "y", "z"}) {
      if (pcl::getFieldIndex(blob, name) < 0) {
        *missing = name;
        return 2;
      }
    }
    cloud.clear();
    if (static_cast<std::size_t>(blob.width) * blob.height != 0)
      pcl::fromPCLPointCloud2(blob, cloud);
    // As pcl::io::loadPCDFile gives a typed cloud: with the header's VIEWPOINT.
    cloud.sensor_origin_ = origin;
    cloud.sensor_orientation_ = orientation;
    return 0;
  } catch (...) {
    return 1;
  }
}

int VoxelGrid(const ColorCloud::ConstPtr& in, float leaf, ColorCloud& out) {
  try {
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(in);
    grid.filter(out);
    return 0;
  } catch (...) {
    return 1;
  }
}

int OutlierRemovalPcl(const ColorCloud::ConstPtr& in, int mean_k, double stddev_mul,
                      ColorCloud& out) {
  try {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZRGB> sor;
    sor.setInputCloud(in);
    sor.setMeanK(mean_k);
    sor.setStddevMulThresh(stddev_mul);
    sor.filter(out);
    return 0;
  } catch (...) {
    return 1;
  }
}

constexpr PluginApi kApi{kPluginAbi, SavePly, ReadPcd, VoxelGrid, OutlierRemovalPcl};

}  // namespace
}  // namespace headway::pointcloud

extern "C" __attribute__((visibility("default"))) const headway::pointcloud::PluginApi*
headway_pcl_plugin_api() {
  // PCL prints its readers' complaints to stderr; a command reports a bad file in one line of
  // its own (the status each entry returns).
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  return &headway::pointcloud::kApi;
}
