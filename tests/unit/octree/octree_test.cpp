#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "headway/core/options.hpp"
#include "headway/io/cloud_io.hpp"
#include "headway/io/error.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/octree/octree_map.hpp"
#include "headway/sim/simulate.hpp"
#include "map_truth.hpp"
#include "sim_frames.hpp"
#include "test_helpers.hpp"

namespace headway::octree {
namespace {

// A wall at x = 1 m from z = 0 to 2 m seen from the origin, a floor below it.
octomap::OcTree WallTree() {
  octomap::OcTree tree(0.1);
  octomap::Pointcloud scan;
  for (double y = -1.0; y <= 1.0; y += 0.05) {
    for (double z = 0.05; z <= 2.0; z += 0.05) scan.push_back(1.02f, y, z);
  }
  tree.insertPointCloud(scan, octomap::point3d(0.0f, 0.0f, 1.0f));
  return tree;
}

TEST(ProjectOctree, BandSelectsOccupiedAndFreeCells) {
  const octomap::OcTree tree = WallTree();
  const core::OccupancyGrid grid = ProjectOctree(tree, 0.2, 1.5);
  EXPECT_DOUBLE_EQ(grid.resolution(), 0.1);
  const auto wall = grid.CellOf({1.05, 0.0});
  const auto air = grid.CellOf({0.5, 0.0});
  ASSERT_TRUE(wall && air);
  EXPECT_EQ(grid.at(wall->x(), wall->y()), 100);
  EXPECT_EQ(grid.at(air->x(), air->y()), 0);
  // Behind the wall nothing was seen; a band above the wall sees only free space.
  int unknown = 0;
  for (auto v : grid.data()) unknown += v == core::kUnknownOccupancy;
  EXPECT_GT(unknown, 0);
  const core::OccupancyGrid high = ProjectOctree(tree, 2.2, 3.0);
  for (auto v : high.data()) EXPECT_NE(v, 100);
}

TEST(CloudIo, PcdAndOctreeRoundTrip) {
  testing::TempDir dir;
  io::ColorCloud cloud;
  pcl::PointXYZRGB p;
  p.x = 1.5f, p.y = -2.0f, p.z = 0.25f, p.r = 10, p.g = 20, p.b = 30;
  cloud.push_back(p);
  io::WritePointCloudPcd(dir / "c.pcd", cloud);
  const io::ColorCloud back = io::ReadPointCloudPcd(dir / "c.pcd");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_FLOAT_EQ(back[0].y, -2.0f);
  EXPECT_EQ(back[0].g, 20);
  io::WritePointCloudPcd(dir / "empty.pcd", io::ColorCloud());
  EXPECT_EQ(io::ReadPointCloudPcd(dir / "empty.pcd").size(), 0u);

  const octomap::OcTree tree = WallTree();
  io::WriteOctree(dir / "m.bt", tree);
  const auto read = io::ReadOctree(dir / "m.bt");
  EXPECT_EQ(read->size(), tree.size());
  EXPECT_DOUBLE_EQ(read->getResolution(), 0.1);
  testing::WriteText(dir / "bad.bt", "not an octree\n");
  testing::ExpectErrorContaining<io::DataError>([&] { io::ReadOctree(dir / "bad.bt"); }, "bad.bt");
  testing::ExpectErrorContaining<io::DataError>([&] { io::ReadPointCloudPcd(dir / "none.pcd"); },
                                                "none.pcd");
}

TEST(BuildMaps, RejectsBadOptionsAndUnreadableDepth) {
  OctreeOptions o;
  o.prob_hit = 0.4;
  EXPECT_FALSE(o.IsValid(nullptr));
  EXPECT_THROW(core::RequireValid(o), std::invalid_argument);
  testing::TempDir dir;
  io::Sequence seq;
  seq.frames.push_back({0.0, dir / "missing_rgb.png", 0.0, dir / "missing.png"});
  MapFrame f;
  core::CameraIntrinsics k = core::TumPreset(core::TumCamera::kFreiburg3);
  testing::ExpectErrorContaining<io::DataError>(
      [&] { BuildMaps(io::SequenceFrames(seq), {f}, k, OctreeOptions{}); }, "missing.png");
}

std::string Bytes(const octomap::OcTree& tree) {
  std::ostringstream s;
  tree.writeBinaryConst(s);
  return s.str();
}

// The figures on a simulated roadway at the true poses (a 3 Hz version of `small`,
// rendered into memory: no files), and output independent of the thread count.
void CheckSparseRays(const testing::SimulatedFrames& sim, const std::vector<MapFrame>& frames,
                     const core::CameraIntrinsics& camera, const OctreeOptions& o) {
  OctreeOptions sparse = o;
  sparse.ray_spacing = 0.7;
  const OctreeResult all = BuildMaps(sim.frames, frames, camera, o);
  const OctreeResult some = BuildMaps(sim.frames, frames, camera, sparse);
  EXPECT_EQ(all.stats.ray_every, 1);
  EXPECT_EQ(some.stats.ray_every, static_cast<int>(std::floor(0.7 * 0.05 * camera.fx / 8.0)));
  EXPECT_LT(some.stats.points_inserted, all.stats.points_inserted * 3 / 4);
  ASSERT_EQ(some.cloud.size(), all.cloud.size());
  for (std::size_t i = 0; i < all.cloud.size(); ++i) {
    ASSERT_EQ(some.cloud[i].getVector3fMap(), all.cloud[i].getVector3fMap());
  }
}

TEST(BuildMaps, SimulatedRoadwayAgainstTrueSurfaces) {
  sim::SimOptions s = sim::Preset("small");
  s.camera.rate = 3.0;
  const testing::SimulatedFrames sim = testing::RenderInMemory(s);
  const core::CameraIntrinsics& camera = sim.recording.camera.intrinsics;
  OctreeOptions o;
  const auto frames = SelectMapFrames(sim.frames, sim.recording.groundtruth, nullptr, o);
  // At 3 Hz the machine moves its readings half a voxel or more between frames: every frame goes
  // into the cloud (cloud_min_shift); a voxel or more except where it stands or turns slowly:
  // most go into the octree too (min_shift; 101 of 104).
  ASSERT_EQ(frames.size(), sim.frames.size());
  const auto with_rays =
      std::count_if(frames.begin(), frames.end(), [](const MapFrame& m) { return m.rays; });
  EXPECT_LT(with_rays, static_cast<long>(frames.size()));
  EXPECT_GT(with_rays, static_cast<long>(frames.size() * 9 / 10));
  o.threads = 2;
  const OctreeResult r = BuildMaps(sim.frames, frames, camera, o);
  const auto f =
      testing::CheckMapsAgainstScene(sim::BuildMapScene(s), frames, camera, o, *r.tree, r.cloud);
  // Measured 96.5 %, 94.8 %, 1.4 cm at 15 Hz.
  EXPECT_GE(f.NearSurfacePercent(), 95.0);
  EXPECT_GE(f.ObservedOccupiedPercent(), 90.0);
  EXPECT_LE(f.cloud_rms, 0.02);
  EXPECT_GT(f.cloud_points, 10000u);

  const core::OccupancyGrid grid = ProjectOctree(*r.tree, o.band_min, o.band_max);
  int occupied = 0, free = 0;
  for (auto v : grid.data()) occupied += v == 100, free += v == 0;
  EXPECT_GT(occupied, 100);
  EXPECT_GT(free, occupied);  // the roadway between its walls

  OctreeOptions one = o;
  one.threads = 1;
  const std::vector<MapFrame> some(frames.begin(), frames.begin() + 20);
  const OctreeResult r1 = BuildMaps(sim.frames, some, camera, one);
  const OctreeResult r2 = BuildMaps(sim.frames, some, camera, o);
  EXPECT_EQ(Bytes(*r1.tree), Bytes(*r2.tree));
  ASSERT_EQ(r1.cloud.size(), r2.cloud.size());
  for (std::size_t i = 0; i < r1.cloud.size(); i += 97) {
    EXPECT_EQ(r1.cloud[i].getVector3fMap(), r2.cloud[i].getVector3fMap());
  }

  // Fewer octree rays (ray_spacing): the cloud is untouched, the octree gets fewer endpoints and
  // still lies on the surfaces. At 0.7 voxels and 525 px: rays from every 2nd sampled pixel.
  CheckSparseRays(sim, some, camera, o);
}

}  // namespace
}  // namespace headway::octree
