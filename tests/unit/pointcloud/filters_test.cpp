#include <gtest/gtest.h>

#include <cmath>
#include <flann/flann.hpp>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../../../lib/pointcloud/src/neighbours.hpp"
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

// FLANN's exact k-d tree, as PCL's StatisticalOutlierRemoval searches it (leaves of 15, exact,
// unsorted): the mean distance to the mean_k nearest other points.
std::vector<float> MeanNeighbourDistancesWithFlann(std::vector<float> xyz, int mean_k) {
  const std::size_t m = xyz.size() / 3;
  const int count = mean_k + 1;
  ::flann::Index<::flann::L2_Simple<float>> index(::flann::Matrix<float>(xyz.data(), m, 3),
                                                  ::flann::KDTreeSingleIndexParams(15));
  index.buildIndex();
  ::flann::SearchParams params(-1, 0.0f, false);
  params.cores = 1;
  std::vector<int> found(m * count);
  std::vector<float> dists(m * count);
  ::flann::Matrix<int> found_m(found.data(), m, count);
  ::flann::Matrix<float> dists_m(dists.data(), m, count);
  index.knnSearch(::flann::Matrix<float>(xyz.data(), m, 3), found_m, dists_m, count, params);
  std::vector<float> mean(m);
  for (std::size_t i = 0; i < m; ++i) {
    double sum = 0.0;
    for (int k = 1; k < count; ++k) sum += std::sqrt(static_cast<double>(dists_m[i][k]));
    mean[i] = static_cast<float>(sum / mean_k);
  }
  return mean;
}

// The grid's searches give FLANN's distances to the bit on the clouds that try them: a noisy
// wall with strays, a 1 cm lattice (equal distances everywhere, points on cell faces) with
// duplicated points, a plane and a line (extents of zero), clusters 100 m apart (a box mostly
// empty, so the grid is made finer; searches past its rings), every point in one place, a pile
// of equal points among others (a cell left to the tree), and a cloud far from the origin; on
// one and on three threads.
TEST(OutlierRemoval, GridNeighboursAreFlannsToTheBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  std::vector<std::pair<std::string, std::vector<float>>> clouds;
  auto add = [](std::vector<float>& c, float x, float y, float z) { c.insert(c.end(), {x, y, z}); };
  {
    std::vector<float> c;
    for (int i = 0; i < 150; ++i) {
      for (int j = 0; j < 100; ++j) add(c, 0.01f * i, 0.01f * j, 2.0f + noise(rng));
    }
    for (int k = 0; k < 500; ++k) add(c, u(rng), u(rng), 1.0f + 0.5f * u(rng));
    clouds.emplace_back("wall and strays", c);
  }
  {
    std::vector<float> c;
    for (int i = 0; i < 30; ++i) {
      for (int j = 0; j < 30; ++j) {
        for (int k = 0; k < 12; ++k) add(c, 0.01f * i, 0.01f * j, 0.01f * k);
      }
    }
    for (int k = 0; k < 2000; ++k) add(c, c[3 * (k * 7)], c[3 * (k * 7) + 1], c[3 * (k * 7) + 2]);
    clouds.emplace_back("lattice with duplicates", c);
  }
  {
    std::vector<float> plane, line;
    for (int k = 0; k < 8000; ++k) add(plane, u(rng), u(rng), 0.5f);
    for (int k = 0; k < 3000; ++k) add(line, 3.0f * u(rng), -2.0f, 0.25f);
    clouds.emplace_back("plane", plane);
    clouds.emplace_back("line", line);
  }
  {
    std::vector<float> c;
    for (int cluster = 0; cluster < 4; ++cluster) {
      for (int k = 0; k < 3000; ++k) {
        add(c, 100.0f * cluster + 0.3f * u(rng), 0.3f * u(rng),
            50.0f * (cluster % 2) + 0.3f * u(rng));
      }
    }
    for (int k = 0; k < 30; ++k) add(c, 400.0f * u(rng), 400.0f * u(rng), 400.0f * u(rng));
    clouds.emplace_back("clusters and lone points", c);
  }
  {
    std::vector<float> same;
    for (int k = 0; k < 100; ++k) add(same, 1.5f, -2.5f, 3.5f);
    clouds.emplace_back("one place", same);
  }
  {
    // 3 000 points in one place among 3 000 spread ones: a cell too dense to scan.
    std::vector<float> pile;
    for (int k = 0; k < 3000; ++k) add(pile, 0.25f, 0.5f, 0.75f);
    for (int k = 0; k < 3000; ++k) add(pile, u(rng), u(rng), u(rng));
    clouds.emplace_back("a pile among others", pile);
  }
  {
    std::vector<float> c;
    for (int k = 0; k < 20000; ++k)
      add(c, -1234.5f + 2.0f * u(rng), 6543.25f + u(rng), 0.1f * u(rng));
    clouds.emplace_back("far from the origin", c);
  }
  for (const auto& [name, xyz] : clouds) {
    for (const int mean_k : {20, 5}) {
      const std::vector<float> flann = MeanNeighbourDistancesWithFlann(xyz, mean_k);
      for (const unsigned threads : {1u, 3u}) {
        std::vector<float> ours(xyz.size() / 3, -1.0f);
        internal::MeanNeighbourDistances(xyz.data(), ours.size(), mean_k, threads, ours.data());
        ASSERT_EQ(ours.size(), flann.size()) << name;
        for (std::size_t i = 0; i < ours.size(); ++i) {
          ASSERT_EQ(ours[i], flann[i]) << name << ", k " << mean_k << ", point " << i;
        }
      }
    }
  }
  // Too few points for mean_k neighbours: nothing to search (the filter keeps them all).
  const std::vector<float> few(3 * 5, 1.0f);
  std::vector<float> means(5, -1.0f);
  internal::MeanNeighbourDistances(few.data(), 5, 20, 2, means.data());
  EXPECT_EQ(means, std::vector<float>(5, 0.0f));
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
