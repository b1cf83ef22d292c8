#include "../../../lib/octree/src/voxel_accumulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "headway/pointcloud/pcl_ops.hpp"

namespace headway::octree::internal {
namespace {

// Clouds fed one at a time give what pcl::VoxelGrid gives on their concatenation: the same
// voxels in the same order, the same colours, coordinates to float rounding.
TEST(VoxelAccumulator, IsPclsVoxelGridOfTheConcatenation) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    // A room of 6 x 4 x 3 m around a point 40 m from the origin (negative coordinates too, where
    // floor and truncation differ), several clouds overlapping in the same voxels.
    std::uniform_real_distribution<float> x(-43.0f, -37.0f), y(-2.0f, 2.0f), z(-0.5f, 2.5f);
    std::uniform_int_distribution<int> colour(0, 255);
    VoxelAccumulator acc(0.02);
    auto all = std::make_shared<pointcloud::ColorCloud>();
    for (int c = 0; c < 5; ++c) {
      pointcloud::ColorCloud cloud;
      for (int k = 0; k < 40000; ++k) {
        pcl::PointXYZRGB p;
        // Half the points on a few planes, so that voxels hold many points.
        p.x = k % 2 ? x(rng) : -40.0f + 0.01f * static_cast<float>(k % 300);
        p.y = y(rng);
        p.z = k % 3 ? z(rng) : 1.0f;
        p.r = static_cast<std::uint8_t>(colour(rng));
        p.g = static_cast<std::uint8_t>(colour(rng));
        p.b = static_cast<std::uint8_t>(colour(rng));
        cloud.push_back(p);
      }
      acc.Add(cloud);
      *all += cloud;
    }
    const pointcloud::ColorCloud ours = acc.Centroids();
    const pointcloud::ColorCloud pcl = pointcloud::VoxelGridWithPcl(all, 0.02f);
    EXPECT_EQ(acc.points(), all->size());
    ASSERT_EQ(ours.size(), pcl.size()) << "seed " << seed;
    ASSERT_EQ(acc.voxels(), pcl.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < ours.size(); ++i) {
      worst = std::max({worst, std::abs(double{ours[i].x} - pcl[i].x),
                        std::abs(double{ours[i].y} - pcl[i].y),
                        std::abs(double{ours[i].z} - pcl[i].z)});
      ASSERT_EQ(ours[i].rgba, pcl[i].rgba) << "voxel " << i;
    }
    EXPECT_LT(worst, 1e-5) << "metres, at 40 m from the origin";
  }
}

// Voxel indices beyond +-2^20 (here 30 km from the origin at 2 cm) take the tuple sort: the same
// order, z index then y then x, as the packed sort nearer the origin.
TEST(VoxelAccumulator, FarVoxelsInTheSameOrder) {
  for (const float far : {0.0f, 30000.0f}) {
    VoxelAccumulator acc(0.02);
    pointcloud::ColorCloud cloud;
    for (const float z : {0.5f, -0.5f}) {
      for (const float y : {-1.0f, 1.0f}) {
        for (const float x : {far + 0.3f, -far - 0.3f, 0.1f}) {
          pcl::PointXYZRGB p;
          p.x = x;
          p.y = y;
          p.z = z;
          cloud.push_back(p);
        }
      }
    }
    acc.Add(cloud);
    const pointcloud::ColorCloud out = acc.Centroids();
    ASSERT_EQ(out.size(), cloud.size()) << far;
    for (std::size_t m = 1; m < out.size(); ++m) {
      const auto before = std::make_tuple(out[m - 1].z, out[m - 1].y, out[m - 1].x);
      EXPECT_LT(before, std::make_tuple(out[m].z, out[m].y, out[m].x)) << far << " voxel " << m;
    }
  }
}

TEST(VoxelAccumulator, NothingFedNothingOut) {
  VoxelAccumulator acc(0.02);
  EXPECT_TRUE(acc.Centroids().empty());
  EXPECT_EQ(acc.points(), 0u);
}

}  // namespace
}  // namespace headway::octree::internal
