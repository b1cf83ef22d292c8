#pragma once
// Checks of 3D maps against the simulator's true surfaces (tests and benchmarks only): the
// figures of issue 6, computed from noise-free rays cast through the scene at the true poses.

#include <filesystem>
#include <vector>

#include "headway/core/camera.hpp"
#include "headway/io/cloud_io.hpp"
#include "headway/octree/octree_map.hpp"
#include "headway/sim/scene.hpp"

namespace headway::testing {

struct MapTruthFigures {
  std::size_t occupied_voxels = 0;        // occupied octree voxels at the finest resolution
  std::size_t occupied_near_surface = 0;  // ... within one voxel (26-neighbourhood) of a true one
  std::size_t observed_surface = 0;       // true surface voxels seen by some true ray in range
  std::size_t observed_occupied = 0;      // ... that the octree holds as occupied
  double cloud_rms = 0.0;                 // metres, point-to-true-surface (plane of nearest hit)
  std::size_t cloud_points = 0;
  std::size_t cloud_far = 0;    // points farther than 5 cm from every true surface sample
  double cloud_rms_near = 0.0;  // metres, RMS of the other points
  std::vector<Eigen::Vector3f> far_points;  // the far points themselves
  double NearSurfacePercent() const {
    return 100.0 * occupied_near_surface / std::max<std::size_t>(1, occupied_voxels);
  }
  double ObservedOccupiedPercent() const {
    return 100.0 * observed_occupied / std::max<std::size_t>(1, observed_surface);
  }
};

// The simulated sequence's options (its sim.yaml) and scene in the map frame.
sim::Scene ReadMapScene(const std::filesystem::path& sequence);

// `true_frames` carry the true camera poses; rays are cast at the pixels the maps sampled
// (options.pixel_step) out to options.max_range: what a perfect sensor would have observed. The
// true surface samples the cloud is measured against reach a little farther (1.25 x max_range),
// since noisy readings inside max_range come from surfaces just beyond it.
MapTruthFigures CheckMapsAgainstScene(const sim::Scene& map_scene,
                                      const std::vector<octree::MapFrame>& true_frames,
                                      const core::CameraIntrinsics& camera,
                                      const octree::OctreeOptions& options,
                                      const octomap::OcTree& tree, const io::ColorCloud& cloud);

}  // namespace headway::testing
