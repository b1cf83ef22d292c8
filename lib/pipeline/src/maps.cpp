#include "headway/pipeline/maps.hpp"

#include <fmt/printf.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "headway/core/frames.hpp"
#include "headway/core/options.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/cloud_io.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/map_server.hpp"
#include "headway/io/run_cache.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/pipeline/workspace.hpp"
#include "headway/render/map_images.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

// octree_summary.txt.
std::string OctreeSummary(const octree::OctreeStats& s, const fs::path& poses,
                          std::size_t repeating) {
  std::string buf;
  buf = fmt::sprintf(
      "poses: %s\nframes: %zu\nframes_octree: %zu\nframes_repeating: %zu\npoints_inserted: %zu\n"
      "cloud_points_raw: %zu\n"
      "cloud_points: %zu\noccupied_leaves: %zu\nfree_leaves: %zu\n"
      "cloud_points_voxel_input: %zu\nray_every: %d\nseconds_loading: %.3f\n"
      "seconds_octree: %.3f\n"
      "seconds_cloud: %.3f\nseconds_cloud_voxel: %.3f\nseconds_total: %.3f\n"
      "frames_per_second: %.2f\n",
      poses.string().c_str(), s.frames, s.frames_octree, repeating, s.points_inserted,
      s.cloud_points_raw, s.cloud_points, s.occupied_leaves, s.free_leaves,
      s.cloud_points_voxel_input, s.ray_every, s.seconds_loading, s.seconds_octree, s.seconds_cloud,
      s.seconds_cloud_voxel, s.seconds_total, s.frames / std::max(1e-9, s.seconds_total));
  return buf;
}

}  // namespace

OctreeReport Octree(const OctreeRequest& request, const core::ProgressFn& progress) {
  octree::OctreeOptions o = request.options;
  core::RequireValid(o);
  const fs::path& ws = request.workspace;
  const io::Manifest manifest = io::ReadManifest(ws);
  // A roadway to survey: the cloud reaches the walls (OctreeOptions::cloud_max_range).
  if (o.cloud_max_range == 0.0 && fs::exists(manifest.sequence / "roadway.yaml")) {
    o.cloud_max_range = std::max(o.max_range, octree::kSurveyCloudRange);
  }
  const io::Sequence seq = io::ReadWorkspaceSequence(manifest);
  const fs::path poses = request.poses.empty() ? DefaultPosesFile(ws) : request.poses;
  if (!fs::exists(poses)) {
    throw io::DataError(poses, "", "missing: run `headway odometry WS` first or give --poses");
  }
  // Idempotent for the workspace's own trajectories; puts a ground truth in another world frame
  // (e.g. groundtruth.txt) into the run's map frame.
  const core::Trajectory T_map_camera = core::CameraTrajectoryInMapFrame(
      io::ReadTumTrajectory(poses), manifest.camera.mounting.T_body_camera);
  if (T_map_camera.empty()) throw io::DataError(poses, "", "no poses");
  std::vector<std::size_t> keyframes;
  if (o.keyframes_only) {
    if (!fs::exists(ws / "keyframes.txt")) {
      throw io::DataError(ws / "keyframes.txt", "", "missing: run `headway odometry WS` first");
    }
    for (const auto& k : io::ReadKeyframes(ws / "keyframes.txt")) keyframes.push_back(k.frame);
  }
  std::size_t repeating = 0;  // frames left out as repeating the last one's rays (min_shift)
  const io::SequenceFrames source(seq, request.cache ? &request.cache->depth : nullptr);
  const auto frames = octree::SelectMapFrames(
      source, T_map_camera, o.keyframes_only ? &keyframes : nullptr, o, &repeating);
  if (frames.empty()) {
    throw io::DataError(poses, "", "no pose within max_pose_gap of any frame of the sequence");
  }
  const octree::OctreeResult r =
      octree::BuildMaps(source, frames, seq.camera.intrinsics, o, progress);
  const core::OccupancyGrid grid = octree::ProjectOctree(*r.tree, o.band_min, o.band_max);

  io::WritePointCloudPcd(ws / "cloud.pcd", r.cloud);
  std::vector<std::string> outputs{"cloud.pcd",       "map.bt",         "octree_grid.yaml",
                                   "octree_grid.pgm", "octree_top.png", "octree_summary.txt"};
  if (request.ply) {
    io::WritePointCloudPly(ws / "cloud.ply", r.cloud);
    outputs.push_back("cloud.ply");
  }
  io::WriteOctree(ws / "map.bt", *r.tree);
  io::WriteOccupancyMap(ws / "octree_grid.yaml", grid);
  // Top view: the cloud below the band's top (not the roof) over the projected grid.
  render::TopViewOptions view;
  view.z_max = o.band_max;
  io::WriteBytesAtomically(ws / "octree_top.png",
                           io::EncodePicture(render::RenderCloudTopView(r.cloud, &grid, view)));
  const std::string summary = OctreeSummary(r.stats, poses, repeating);
  io::WriteAtomically(ws / "octree_summary.txt", [&](std::ostream& out) { out << summary; });
  io::RecordStage(ws, "octree", FlattenOptions(o), {poses}, outputs);
  OctreeReport report;
  report.stats = r.stats;
  report.grid_width = grid.width();
  report.grid_height = grid.height();
  return report;
}

}  // namespace headway::pipeline
