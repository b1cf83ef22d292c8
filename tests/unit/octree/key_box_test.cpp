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

}  // namespace
}  // namespace headway::octree::internal
