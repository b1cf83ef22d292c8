#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>

#include "headway/pointcloud/pcl_ops.hpp"

namespace headway::pointcloud {
namespace {

// A wall of points 1 cm apart with noise, and strays scattered in front of it: the parallel
// filter must keep exactly the points PCL's keeps, in the same order, and drop the strays.
TEST(OutlierRemoval, KeepsThePointsPclKeeps) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, 0.002f);
    std::uniform_real_distribution<float> anywhere(-1.0f, 1.0f);
    auto cloud = std::make_shared<ColorCloud>();
    for (int i = 0; i < 200; ++i) {
      for (int j = 0; j < 150; ++j) {
        pcl::PointXYZRGB p;
        p.x = 0.01f * i - 1.0f;
        p.y = 0.01f * j - 0.75f;
        p.z = 2.0f + noise(rng);
        p.r = static_cast<std::uint8_t>(i);
        p.g = static_cast<std::uint8_t>(j);
        cloud->push_back(p);
      }
    }
    const std::size_t wall = cloud->size();
    for (int k = 0; k < 300; ++k) {
      pcl::PointXYZRGB p;
      p.x = anywhere(rng);
      p.y = anywhere(rng);
      p.z = 1.0f + 0.5f * anywhere(rng);
      cloud->push_back(p);
    }
    const ColorCloud ours = RemoveStatisticalOutliers(*cloud, 20, 2.0);
    const ColorCloud pcl = RemoveStatisticalOutliersWithPcl(cloud, 20, 2.0);
    ASSERT_EQ(ours.size(), pcl.size()) << "seed " << seed;
    for (std::size_t i = 0; i < ours.size(); ++i) {
      ASSERT_EQ(ours[i].x, pcl[i].x);
      ASSERT_EQ(ours[i].y, pcl[i].y);
      ASSERT_EQ(ours[i].z, pcl[i].z);
      ASSERT_EQ(ours[i].rgba, pcl[i].rgba);
    }
    // Most strays go, the wall stays.
    EXPECT_GT(ours.size(), wall * 95 / 100);
    EXPECT_LT(ours.size(), wall + 100);
  }
}

TEST(OutlierRemoval, EmptyCloud) {
  EXPECT_TRUE(RemoveStatisticalOutliers(ColorCloud(), 20, 2.0).empty());
}

// Clouds of the kinds the octree filters (a room's frame: planes at voxel boundaries, many
// points a voxel; a scatter far from the origin, with negative coordinates; points with NaN in a
// cloud that says it is not dense): Headway's voxel grid gives PCL's points to the bit, in
// PCL's order.
TEST(VoxelGrid, IsPclsVoxelGridToTheBit) {
  for (const unsigned seed : {1u, 2u, 3u, 4u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::uniform_int_distribution<int> colour(0, 255);
    auto cloud = std::make_shared<ColorCloud>();
    const float offset = seed % 2 ? 0.0f : -1234.5f;
    for (int k = 0; k < 60000; ++k) {
      pcl::PointXYZRGB p;
      // A third on the plane x = 0.3 (a face of 5 cm voxels), a third on a 1 cm lattice, the
      // rest anywhere in a 4 x 3 x 2.5 m box.
      const int kind = k % 3;
      p.x = offset + (kind == 0   ? 0.3f
                      : kind == 1 ? 0.01f * static_cast<float>(k % 400)
                                  : 4.0f * u(rng) - 2.0f);
      p.y = offset + 3.0f * u(rng) - 1.5f;
      p.z = kind == 1 ? 0.05f * static_cast<float>(k % 50) : 2.5f * u(rng);
      p.r = static_cast<std::uint8_t>(colour(rng));
      p.g = static_cast<std::uint8_t>(colour(rng));
      p.b = static_cast<std::uint8_t>(colour(rng));
      cloud->push_back(p);
    }
    if (seed == 3) {
      cloud->points[17].x = std::numeric_limits<float>::quiet_NaN();
      cloud->points[99].z = std::numeric_limits<float>::infinity();
      cloud->is_dense = false;
    }
    for (const float leaf : {0.05f, 0.02f}) {
      const ColorCloud ours = VoxelGrid(*cloud, leaf);
      const ColorCloud pcl = VoxelGridWithPcl(cloud, leaf);
      ASSERT_EQ(ours.size(), pcl.size()) << "seed " << seed << " leaf " << leaf;
      ASSERT_GT(ours.size(), 1000u);
      ASSERT_LT(ours.size(), cloud->size());
      EXPECT_EQ(ours.width, pcl.width);
      EXPECT_EQ(ours.height, pcl.height);
      EXPECT_EQ(ours.is_dense, pcl.is_dense);
      for (std::size_t i = 0; i < ours.size(); ++i) {
        ASSERT_EQ(ours[i].x, pcl[i].x) << "voxel " << i;
        ASSERT_EQ(ours[i].y, pcl[i].y) << "voxel " << i;
        ASSERT_EQ(ours[i].z, pcl[i].z) << "voxel " << i;
        ASSERT_EQ(ours[i].rgba, pcl[i].rgba) << "voxel " << i;
      }
    }
  }
}

TEST(VoxelGrid, EmptyAndOversizedClouds) {
  EXPECT_TRUE(VoxelGrid(ColorCloud(), 0.05f).empty());
  ColorCloud wide;
  pcl::PointXYZRGB a, b;
  b.x = b.y = b.z = 3000.0f;  // (3 km / 1 cm)^3 voxels: past 32-bit indices
  wide.push_back(a);
  wide.push_back(b);
  EXPECT_THROW(VoxelGrid(wide, 0.01f), std::length_error);
}

}  // namespace
}  // namespace headway::pointcloud
