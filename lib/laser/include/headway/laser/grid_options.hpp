#pragma once
// The `grid` stage's options in one place: the occupancy update and the laser SLAM.

#include "headway/laser/occupancy.hpp"
#include "headway/laser/odometry_noise.hpp"
#include "headway/laser/slam.hpp"

namespace headway::laser {

struct GridOptions {
  OccupancyOptions occupancy;
  SlamOptions slam;
  OdometryNoise noise;           // for --noisy-odometry
  double max_pose_gap = 0.2;     // seconds: a scan needs a camera pose this near (interpolated)
  double composite_z_max = 3.0;  // composite.png shows cloud points below this map Z (metres)
};

template <typename Io>
void Fields(Io& io, GridOptions& o) {
  io.Section("grid");
  Fields(io, o.occupancy);
  io.Field("max_pose_gap", o.max_pose_gap);
  io.Field("composite_z_max", o.composite_z_max);
  io.Section("slam");
  Fields(io, o.slam);
  io.EndSection();
  io.Section("odometry_noise");
  io.Field("scale_error", o.noise.scale_error);
  io.Field("heading_drift", o.noise.heading_drift);
  io.Field("translation_noise", o.noise.translation_noise);
  io.Field("rotation_noise", o.noise.rotation_noise);
  io.Field("rotation_noise_floor", o.noise.rotation_noise_floor);
  io.Field("seed", o.noise.seed);
  io.EndSection();
  io.EndSection();
}

}  // namespace headway::laser
