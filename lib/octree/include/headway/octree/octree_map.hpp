#pragma once
// `headway octree`: the dense coloured point cloud and the OctoMap occupancy octree built from the
// depth frames at given camera poses, and the 2D map of the octree within a height band.
//
// Frames: poses are T_map_camera (docs/formats.md, "Frames"); every output is in the map frame.

#include <octomap/OcTree.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "headway/core/camera.hpp"
#include "headway/core/grid.hpp"
#include "headway/core/pose.hpp"
#include "headway/core/progress.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/core/trajectory.hpp"
#include "headway/pointcloud/filters.hpp"

namespace headway::octree {

// Metres the cloud reaches for a roadway survey (see cloud_max_range): the walls from 4.3 m,
// with the depth noise at 6 m about 5 cm a reading, which the profile's medians over hundreds of
// readings a section absorb.
constexpr double kSurveyCloudRange = 6.0;

struct OctreeOptions {
  double resolution = 0.05;  // octree leaf edge, metres
  // Metres from the camera: nearer readings are inserted as hits and go into the cloud, farther
  // ones only clear free space up to this range. RGB-D depth noise grows with range squared
  // (about 1.4e-3 z^2: 2 cm at 4 m, a whole 5 cm voxel at 6 m).
  double max_range = 4.0;
  double min_range = 0.1;  // metres; nearer readings are dropped
  int pixel_step = 2;      // back-project every n-th pixel along u and v
  // Voxels (0 = every back-projected pixel): the octree's rays start from every k-th
  // back-projected pixel along u and v, the largest k that keeps neighbouring rays at most this
  // many voxels apart at max_range (k = floor(ray_spacing * resolution * fx /
  // (max_range * pixel_step)), at least 1); the cloud keeps every back-projected pixel. Nearer
  // rays hit the same voxels and add the same hits and misses again.
  double ray_spacing = 0.0;
  bool keyframes_only = false;
  // Voxels (0 = every frame): a frame's rays go into the octree only when some reading within
  // max_range could land this many voxels from where it would from the pose of the last frame
  // whose rays did, bounded by |t| + angle * max_range. Nearer than one voxel, its readings fall
  // in the voxels that frame's hit or their neighbours, and add the same hits and misses again
  // (measured against 0.5 on every simulated sequence with its true surfaces and on 7-Scenes:
  // docs/maps.md).
  double min_shift = 1.0;
  // The same rule for cloud.pcd, against the last frame in the cloud: half a voxel, so that the
  // cloud the survey measures keeps the surface a frame a voxel away would add (one voxel lost
  // 1.8-2.6 % of the observed true surface voxels on the simulated roadways).
  double cloud_min_shift = 0.5;
  // OctoMap's sensor model (its defaults): log-odds update with these hit/miss probabilities,
  // clamped to [clamp_min, clamp_max].
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  // true: each frame's points are discretised to the map resolution and inserted as one scan
  // (OctoMap's insertPointCloud with discretize); false: one ray per point (the naive baseline).
  bool discretize = true;
  double cloud_voxel = 0.02;  // cloud.pcd voxel-grid leaf, metres
  // Metres from the camera the readings of cloud.pcd reach; 0: max_range, except that the
  // octree stage of a sequence with a roadway design (roadway.yaml) makes it
  // kSurveyCloudRange, for `profile`: a camera looking along a 4.5 m wide roadway with a
  // 63-degree field of view first sees the walls 4.3 m away, beyond the octree's 4 m.
  double cloud_max_range = 0.0;
  int outlier_neighbours = 20;  // statistical outlier removal: k neighbours (0 = off)
  double outlier_stddev = 2.0;  // ... and the threshold in standard deviations of mean distance
  // Height band of octree_grid, along map Z, metres, relative to the first body pose.
  double band_min = 0.2;
  double band_max = 3.0;
  double max_pose_gap = 0.02;  // seconds between a frame and its pose (interpolated within)
  int threads = 0;             // frame loading and back-projection; 0 = all cores

  // Throws nothing; `why` gets the first reason they are invalid.
  bool IsValid(std::string* why) const;
};

template <typename Io>
void Fields(Io& io, OctreeOptions& o) {
  io.Section("octree");
  io.Field("resolution", o.resolution);
  io.Field("max_range", o.max_range);
  io.Field("min_range", o.min_range);
  io.Field("pixel_step", o.pixel_step);
  io.Field("ray_spacing", o.ray_spacing);
  io.Field("keyframes_only", o.keyframes_only);
  io.Field("min_shift", o.min_shift);
  io.Field("cloud_min_shift", o.cloud_min_shift);
  io.Field("prob_hit", o.prob_hit);
  io.Field("prob_miss", o.prob_miss);
  io.Field("clamp_min", o.clamp_min);
  io.Field("clamp_max", o.clamp_max);
  io.Field("discretize", o.discretize);
  io.Field("cloud_voxel", o.cloud_voxel);
  io.Field("cloud_max_range", o.cloud_max_range);
  io.Field("outlier_neighbours", o.outlier_neighbours);
  io.Field("outlier_stddev", o.outlier_stddev);
  io.Field("band_min", o.band_min);
  io.Field("band_max", o.band_max);
  io.Field("max_pose_gap", o.max_pose_gap);
  io.Field("threads", o.threads);
  io.EndSection();
}

// A frame of the source with its pose.
struct MapFrame {
  std::size_t index = 0;  // in the source's frames
  double stamp = 0.0;     // seconds
  core::Pose3 T_map_camera;
  bool rays = true;  // its rays go into the octree too; false: into the cloud only
};

// The sequence's frames that have a pose within max_pose_gap (interpolated), optionally only the
// listed keyframe indices, less those that would repeat the last ones (cloud_min_shift against
// the last frame kept, counted in `repeating` when given); of those, `rays` where min_shift holds
// against the last frame with rays. `T_map_camera` must be sorted by stamp.
std::vector<MapFrame> SelectMapFrames(const core::RgbdFrames& source,
                                      const core::Trajectory& T_map_camera,
                                      const std::vector<std::size_t>* keyframes,
                                      const OctreeOptions& options,
                                      std::size_t* repeating = nullptr);

struct OctreeStats {
  std::size_t frames = 0;                            // into the cloud
  std::size_t frames_octree = 0;                     // of which their rays into the octree too
  std::size_t points_inserted = 0;                   // into the octree (after discretisation)
  std::size_t cloud_points_raw = 0;                  // back-projected, before any filter
  std::size_t cloud_points = 0;                      // in cloud.pcd
  std::size_t occupied_leaves = 0, free_leaves = 0;  // after pruning, at any depth
  double seconds_loading = 0.0;              // reading and back-projecting (wall, in parallel)
  double seconds_octree = 0.0;               // insertion
  double seconds_cloud = 0.0;                // voxel grid and outlier removal
  double seconds_cloud_voxel = 0.0;          // of which the voxel grid
  std::size_t cloud_points_voxel_input = 0;  // the frames' filtered clouds, concatenated
  int ray_every = 1;                         // octree rays from every n-th sampled pixel
  double seconds_total = 0.0;
};

struct OctreeResult {
  pointcloud::ColorCloud cloud;           // map frame
  std::unique_ptr<octomap::OcTree> tree;  // pruned
  OctreeStats stats;
};

// Builds the cloud and the octree. Frames are read in parallel and inserted in their order, so the
// output does not depend on the thread count. Throws core::DataError for unreadable images.
// `progress` hears of each frame inserted. `frames` index `source`.
OctreeResult BuildMaps(const core::RgbdFrames& source, const std::vector<MapFrame>& frames,
                       const core::CameraIntrinsics& camera, const OctreeOptions& options,
                       const core::ProgressFn& progress = {});

// The octree within map Z in [band_min, band_max] projected on the map XY plane at the octree's
// resolution: 100 where any voxel in the band is occupied, 0 where voxels are known and all free,
// unknown elsewhere. The grid covers the octree's known XY extent.
core::OccupancyGrid ProjectOctree(const octomap::OcTree& tree, double band_min, double band_max);

}  // namespace headway::octree
