#include "../../../lib/octree/src/key_box.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>

namespace headway::octree::internal {
namespace {

using Keys = std::vector<std::tuple<int, int, int>>;

Keys Sorted(std::vector<octomap::OcTreeKey> keys) {
  Keys out;
  for (const auto& k : keys) out.emplace_back(k[0], k[1], k[2]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// SetRay sets exactly the keys OcTree::computeRayKeys lists, on rays of every kind: random
// directions and lengths, along the axes and the diagonals (direction components of exactly 0),
// from voxel corners, ending in the origin's own voxel; and declines, rather than setting keys
// outside its cube, the rays that leave it.
TEST(KeyBox, SetRayGivesComputeRayKeys) {
  for (const double resolution : {0.05, 0.1}) {
    const octomap::OcTree tree(resolution);
    const int radius = static_cast<int>(std::ceil(4.0 / resolution)) + 2;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> centre(-3.0f, 3.0f), reach(-4.5f, 4.5f);
    std::size_t fast = 0, declined = 0;
    for (int i = 0; i < 3000; ++i) {
      octomap::point3d origin(centre(rng), centre(rng), centre(rng));
      octomap::point3d end = origin + octomap::point3d(reach(rng), reach(rng), reach(rng));
      if (i % 10 == 1) end = origin + octomap::point3d(reach(rng), 0.0f, 0.0f);
      if (i % 10 == 2) end = origin + octomap::point3d(0.0f, reach(rng), reach(rng));
      if (i % 10 == 3) {
        const float a = reach(rng);
        end = origin + octomap::point3d(a, a, -a);
      }
      if (i % 10 == 4) {  // from a voxel corner
        origin =
            octomap::point3d(static_cast<float>(std::round(origin.x() / resolution) * resolution),
                             static_cast<float>(std::round(origin.y() / resolution) * resolution),
                             static_cast<float>(std::round(origin.z() / resolution) * resolution));
      }
      if (i % 10 == 5)
        end = origin + octomap::point3d(0.3f * static_cast<float>(resolution), 0.0f, 0.0f);
      std::optional<KeyBox> box = KeyBox::Around(tree.coordToKey(origin), radius);
      ASSERT_TRUE(box.has_value());
      octomap::KeyRay ray;
      ASSERT_TRUE(tree.computeRayKeys(origin, end, ray));
      const std::vector<octomap::OcTreeKey> expected(ray.begin(), ray.end());
      if (box->SetRay(tree, origin, end)) {
        ++fast;
        EXPECT_EQ(Sorted(box->Keys()), Sorted(expected)) << "ray " << i << " at " << resolution;
      } else {
        ++declined;
        // Declined only because the ray leaves the cube: some key of it lies outside.
        KeyBox check = *KeyBox::Around(tree.coordToKey(origin), radius);
        const bool outside =
            std::any_of(expected.begin(), expected.end(),
                        [&](const octomap::OcTreeKey& k) { return !check.Set(k, true); });
        EXPECT_TRUE(outside) << "ray " << i << " declined inside the cube";
      }
    }
    // 4.5 m reaches past the 4 m cube's faces on some rays only.
    EXPECT_GT(fast, 2000u);
    EXPECT_GT(declined, 10u);
  }
}

// SetRays (eight rays a lane group on AVX-512, one at a time without) sets the union of the
// keys computeRayKeys lists for the rays it does not decline, and declines exactly the rays
// SetRay declines: many rays from one origin, as a frame casts them, of every kind above.
TEST(KeyBox, SetRaysGivesSetRayOnEveryRay) {
  for (const double resolution : {0.05, 0.1}) {
    const octomap::OcTree tree(resolution);
    const int radius = static_cast<int>(std::ceil(4.0 / resolution)) + 2;
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> centre(-3.0f, 3.0f), reach(-4.5f, 4.5f);
    for (int frame = 0; frame < 6; ++frame) {
      octomap::point3d origin(centre(rng), centre(rng), centre(rng));
      if (frame == 1) {  // on voxel corners
        origin =
            octomap::point3d(static_cast<float>(std::round(origin.x() / resolution) * resolution),
                             static_cast<float>(std::round(origin.y() / resolution) * resolution),
                             static_cast<float>(std::round(origin.z() / resolution) * resolution));
      }
      std::vector<octomap::point3d> ends;
      for (int i = 0; i < 5000; ++i) {
        octomap::point3d d(reach(rng), reach(rng), reach(rng));
        if (i % 10 == 1) d = octomap::point3d(d.x(), 0.0f, 0.0f);
        if (i % 10 == 2) d = octomap::point3d(0.0f, d.y(), d.z());
        if (i % 10 == 3) d = octomap::point3d(d.x(), d.x(), -d.x());
        if (i % 10 == 5) d = octomap::point3d(0.3f * static_cast<float>(resolution), 0.0f, 0.0f);
        ends.push_back(origin + d);
      }
      KeyBox one = *KeyBox::Around(tree.coordToKey(origin), radius);
      std::vector<std::size_t> declined_one;
      for (std::size_t i = 0; i < ends.size(); ++i) {
        if (!one.SetRay(tree, origin, ends[i])) declined_one.push_back(i);
      }
      for (const bool vector : {true, false}) {
        KeyBox box = *KeyBox::Around(tree.coordToKey(origin), radius);
        const std::vector<std::size_t> declined = box.SetRays(tree, origin, ends, vector);
        EXPECT_EQ(declined, declined_one) << "frame " << frame << " vector " << vector;
        EXPECT_EQ(Sorted(box.Keys()), Sorted(one.Keys()))
            << "frame " << frame << " vector " << vector;
      }
      // What was set is what computeRayKeys lists for the rays not declined.
      std::vector<octomap::OcTreeKey> expected;
      octomap::KeyRay ray;
      for (std::size_t i = 0, next = 0; i < ends.size(); ++i) {
        if (next < declined_one.size() && declined_one[next] == i) {
          ++next;
          continue;
        }
        ASSERT_TRUE(tree.computeRayKeys(origin, ends[i], ray));
        expected.insert(expected.end(), ray.begin(), ray.end());
      }
      // A declined ray's keys set before it left the cube are keys of that ray: add them all.
      KeyBox all = *KeyBox::Around(tree.coordToKey(origin), radius);
      for (const auto& k : expected) all.Set(k, true);
      for (std::size_t i : declined_one) {
        ASSERT_TRUE(tree.computeRayKeys(origin, ends[i], ray));
        for (const auto& k : ray) all.Set(k, true);
        for (const auto& k : ray) one.Set(k, true);
      }
      EXPECT_EQ(Sorted(one.Keys()), Sorted(all.Keys())) << "frame " << frame;
      EXPECT_GT(declined_one.size(), 10u);
    }
  }
}

}  // namespace
}  // namespace headway::octree::internal
