#include <gtest/gtest.h>

#include <random>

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
    const ColorCloud ours = RemoveStatisticalOutliers(cloud, 20, 2.0);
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
  EXPECT_TRUE(RemoveStatisticalOutliers(std::make_shared<ColorCloud>(), 20, 2.0).empty());
}

}  // namespace
}  // namespace headway::pointcloud
