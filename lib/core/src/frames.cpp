#include "headway/core/frames.hpp"

#include <cmath>

namespace headway::core {

Pose3 DefaultBodyCamera() {
  Eigen::Matrix3d R_body_camera;
  // Columns: the camera axes x, y, z expressed in the body frame.
  R_body_camera << 1, 0, 0,  //
      0, 0, 1,               //
      0, -1, 0;
  return Pose3(R_body_camera, Eigen::Vector3d::Zero());
}

Pose3 DefaultBodyLaser() {
  Eigen::Matrix3d R_body_laser;
  R_body_laser << 0, -1, 0,  //
      1, 0, 0,               //
      0, 0, 1;
  return Pose3(R_body_laser, Eigen::Vector3d::Zero());
}

Mounting DefaultMounting() { return Mounting{DefaultBodyCamera(), DefaultBodyLaser()}; }

Eigen::Matrix3d RotationFromBodyAngles(const BodyAngles& a) {
  return (Eigen::AngleAxisd(a.yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(a.pitch, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(a.roll, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

BodyAngles BodyAnglesFromRotation(const Eigen::Matrix3d& R) {
  // R = Rz(a) Rx(b) Ry(g): R(2,1) = sin b, R(0,1) = -sin a cos b, R(1,1) = cos a cos b,
  // R(2,0) = -cos b sin g, R(2,2) = cos b cos g.
  BodyAngles a;
  a.pitch = std::asin(std::max(-1.0, std::min(1.0, R(2, 1))));
  if (std::abs(R(2, 1)) < 1.0 - 1e-12) {
    a.yaw = std::atan2(-R(0, 1), R(1, 1));
    a.roll = std::atan2(-R(2, 0), R(2, 2));
  } else {
    // Gimbal lock: only yaw + roll (or yaw - roll) is defined; put it all in yaw.
    a.yaw = std::atan2(R(1, 0), R(0, 0));
    a.roll = 0.0;
  }
  return a;
}

Trajectory CameraTrajectoryInMapFrame(const Trajectory& T_world_camera,
                                      const Pose3& T_body_camera) {
  if (T_world_camera.empty()) return {};
  const Pose3 T_world_map = T_world_camera[0].pose * T_body_camera.Inverse();
  return T_world_camera.Transformed(T_world_map.Inverse());
}

}  // namespace headway::core
