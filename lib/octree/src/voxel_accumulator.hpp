#pragma once
// pcl::VoxelGrid over the concatenation of many clouds, fed one cloud at a time and holding only
// each voxel's sums: the octree's cloud.pcd is the voxel grid of every frame's filtered cloud
// (158 M points, 5 GB, on the simulated 60 m roadway), which concatenated first needed twice that
// in memory.
//
// The rules are PCL 1.13's (filters/impl/voxel_grid.hpp, downsample_all_data): a point falls in
// voxel (floor(x / leaf), floor(y / leaf), floor(z / leaf)), computed in float with PCL's
// inverse leaf; a voxel's point is the mean of its points' x, y, z and of their r, g, b, a
// (float sums, truncated to 8 bits); voxels come out ordered by z index, then y, then x, as
// PCL's do. Sums are taken in the order the points arrive, PCL's after its sort: coordinates
// agree to float rounding (a few micrometres at 100 m), colours exactly.

#include <cstddef>
#include <cstdint>

#include "headway/core/flat_map.hpp"
#include "headway/pointcloud/filters.hpp"

namespace headway::octree::internal {

class VoxelAccumulator {
 public:
  explicit VoxelAccumulator(double leaf);
  void Add(const pointcloud::ColorCloud& cloud);
  std::size_t points() const { return points_; }
  std::size_t voxels() const { return sums_.size(); }
  pointcloud::ColorCloud Centroids() const;

 private:
  struct Key {
    std::int32_t i, j, k;
    bool operator==(const Key& o) const { return i == o.i && j == o.j && k == o.k; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& key) const;
  };
  struct Sum {
    float x = 0, y = 0, z = 0, r = 0, g = 0, b = 0, a = 0;
    std::uint32_t n = 0;
  };
  float inverse_leaf_;
  std::size_t points_ = 0;
  core::FlatMap<Key, Sum, KeyHash> sums_;
};

}  // namespace headway::octree::internal
