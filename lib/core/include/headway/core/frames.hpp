#pragma once
// The frames of a Headway run (docs/formats.md, "Frames").
//
// - Camera: optical frame, x right, y down, z forward. Laser: x forward, y left, z up.
// - Body (the roadheader): X right of the heading, Y forward along the roadway midline, Z up.
// - Map frame of a run: the body frame at the first frame. Trajectory files hold T_map_camera
//   (or T_map_body where the file says so); grids lie in the map XY plane.
// - Body angles: R_map_body = Rz(yaw) * Rx(pitch) * Ry(roll), active right-handed rotations:
//   yaw > 0 turns left, pitch > 0 raises the front, roll > 0 lowers the right side.

#include "headway/core/camera.hpp"
#include "headway/core/pose.hpp"
#include "headway/core/trajectory.hpp"

namespace headway::core {

// Sensor mounting on the body.
struct Mounting {
  Pose3 T_body_camera;  // camera optical frame in the body frame
  Pose3 T_body_laser;   // laser frame in the body frame
};

// Camera looking forward, level, at the body origin: x_cam = X, z_cam = Y, y_cam = -Z.
Pose3 DefaultBodyCamera();
// Laser looking forward, level, at the body origin: x_laser = Y, y_laser = -X, z_laser = Z.
Pose3 DefaultBodyLaser();
Mounting DefaultMounting();

// A sequence's camera: intrinsics and where it and the laser sit on the body.
struct CameraConfig {
  CameraIntrinsics intrinsics;
  Mounting mounting = DefaultMounting();
};

// Body angles in radians.
struct BodyAngles {
  double yaw = 0.0;
  double pitch = 0.0;
  double roll = 0.0;
};

Eigen::Matrix3d RotationFromBodyAngles(const BodyAngles& angles);
// Inverse of RotationFromBodyAngles; pitch in [-pi/2, pi/2].
BodyAngles BodyAnglesFromRotation(const Eigen::Matrix3d& R_map_body);

// Re-expresses camera poses given in any world frame in the map frame of the run:
// T_map_camera(t) = (T_world_camera(0) * T_camera_body)^-1 * T_world_camera(t).
Trajectory CameraTrajectoryInMapFrame(const Trajectory& T_world_camera, const Pose3& T_body_camera);

}  // namespace headway::core
