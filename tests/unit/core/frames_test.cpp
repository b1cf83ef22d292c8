#include "headway/core/frames.hpp"

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace headway::core {
namespace {

TEST(Frames, DefaultCameraLooksForwardLevel) {
  const Pose3 T = DefaultBodyCamera();
  // Camera z (optical axis) is body Y (forward), camera x is body X, camera y is body -Z.
  EXPECT_LE((T.rotation() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LE((T.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LE((T.rotation() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(Frames, DefaultLaserLooksForward) {
  const Pose3 T = DefaultBodyLaser();
  EXPECT_LE((T.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LE((T.rotation() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

TEST(Frames, BodyAngleSigns) {
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitY(), right = Eigen::Vector3d::UnitX();
  // Yaw > 0 turns left: forward gains a -X component.
  EXPECT_LT((RotationFromBodyAngles({0.1, 0, 0}) * forward).x(), 0);
  // Pitch > 0 raises the front.
  EXPECT_GT((RotationFromBodyAngles({0, 0.1, 0}) * forward).z(), 0);
  // Roll > 0 lowers the right side.
  EXPECT_LT((RotationFromBodyAngles({0, 0, 0.1}) * right).z(), 0);
}

TEST(Frames, BodyAnglesRoundTrip) {
  for (double yaw : {-2.5, -0.3, 0.0, 0.7, 3.0}) {
    for (double pitch : {-1.2, -0.05, 0.0, 0.4}) {
      for (double roll : {-0.9, 0.0, 0.02, 2.0}) {
        const BodyAngles a = BodyAnglesFromRotation(RotationFromBodyAngles({yaw, pitch, roll}));
        EXPECT_NEAR(a.yaw, yaw, 1e-9);
        EXPECT_NEAR(a.pitch, pitch, 1e-9);
        EXPECT_NEAR(a.roll, roll, 1e-9);
      }
    }
  }
}

TEST(Frames, MapFrameIsFirstBodyFrame) {
  auto world = testing::MakeTrajectory(20);
  const Pose3 T_body_camera = DefaultBodyCamera();
  const Trajectory map = CameraTrajectoryInMapFrame(world, T_body_camera);
  // The first camera pose in the map frame is the mounting itself.
  testing::ExpectPoseNear(map[0].pose, T_body_camera, 1e-12, 1e-12);
  // Relative motion is unchanged.
  testing::ExpectPoseNear(map[3].pose.Inverse() * map[9].pose,
                          world[3].pose.Inverse() * world[9].pose, 1e-12, 1e-12);
}

}  // namespace
}  // namespace headway::core
