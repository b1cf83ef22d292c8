#include "headway/core/pose.hpp"

#include <gtest/gtest.h>

#include <random>

#include "test_helpers.hpp"

namespace headway::core {
namespace {

using testing::ExpectPoseNear;

TEST(Pose3, ExpLogRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 200; ++k) {
    Vector6d xi;
    for (int i = 0; i < 6; ++i) xi[i] = u(rng);
    if (xi.tail<3>().norm() >= M_PI) xi.tail<3>() *= 3.0 / xi.tail<3>().norm();
    const Pose3 T = Pose3::Exp(xi);
    EXPECT_LE((T.Log() - xi).norm(), 1e-9) << xi.transpose();
    ExpectPoseNear(Pose3::Exp(T.Log()), T, 1e-9, 1e-9);
  }
}

TEST(Pose3, SmallAnglesAndIdentity) {
  EXPECT_LE(Pose3::Identity().Log().norm(), 1e-15);
  Vector6d xi;
  xi << 0.1, -0.2, 0.3, 1e-12, -2e-12, 3e-12;
  EXPECT_LE((Pose3::Exp(xi).Log() - xi).norm(), 1e-12);
}

TEST(Pose3, ExpMatchesMatrixExponentialOfTwist) {
  // For a pure rotation about z with translation along z (a screw), exp is known in closed form.
  Vector6d xi;
  xi << 0, 0, 2.0, 0, 0, M_PI / 2;
  const Pose3 T = Pose3::Exp(xi);
  EXPECT_NEAR(T.translation().z(), 2.0, 1e-12);
  EXPECT_NEAR(T.Angle(), M_PI / 2, 1e-12);
}

TEST(Pose3, InverseAndComposition) {
  const Pose3 A(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())),
                Eigen::Vector3d(1, -2, 0.5));
  const Pose3 B(Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitY())),
                Eigen::Vector3d(0.3, 0.2, -4));
  ExpectPoseNear(A * A.Inverse(), Pose3::Identity());
  const Eigen::Vector3d p(0.7, -0.1, 2.0);
  EXPECT_LE(((A * B) * p - A * (B * p)).norm(), 1e-12);
  EXPECT_LE(((A * B).Matrix() - A.Matrix() * B.Matrix()).norm(), 1e-12);
  ExpectPoseNear(Pose3::FromMatrix(A.Matrix()), A);
}

TEST(Pose3, InterpolateHalfway) {
  const Pose3 A = Pose3::Identity();
  const Pose3 B(Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ())),
                Eigen::Vector3d(2, 0, 0));
  const Pose3 M = Interpolate(A, B, 0.5);
  EXPECT_NEAR(M.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(M.Angle(), 0.5, 1e-12);
  ExpectPoseNear(Interpolate(A, B, 0.0), A);
  ExpectPoseNear(Interpolate(A, B, 1.0), B);
}

// T exp(xi) = exp(Ad(T) xi) T, and an information about the left perturbation, turned by
// RightPerturbationInformation, weighs the same perturbation written on the right alike.
TEST(Pose3, AdjointMovesAPerturbationFromRightToLeft) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    Vector6d a, xi;
    for (int i = 0; i < 6; ++i) {
      a[i] = 2.0 * u(rng);
      xi[i] = 1e-3 * u(rng);
    }
    const Pose3 T = Pose3::Exp(a);
    const Vector6d left = T.Adjoint() * xi;
    ExpectPoseNear(T * Pose3::Exp(xi), Pose3::Exp(left) * T, 1e-12, 1e-12);
    Matrix6d M = Matrix6d::Random();
    const Matrix6d info = M * M.transpose();
    const Matrix6d right = RightPerturbationInformation(T, info);
    EXPECT_NEAR(xi.dot(right * xi), left.dot(info * left), 1e-12 * left.dot(info * left));
  }
}

TEST(Pose2, ComposeInverseExpLog) {
  const Pose2 A(1.0, 2.0, 0.5), B(-0.3, 0.4, -2.0);
  const Pose2 I = A * A.Inverse();
  EXPECT_NEAR(I.x(), 0, 1e-12);
  EXPECT_NEAR(I.y(), 0, 1e-12);
  EXPECT_NEAR(I.theta(), 0, 1e-12);
  const Eigen::Vector2d p(0.5, -1.5);
  EXPECT_LE(((A * B) * p - A * (B * p)).norm(), 1e-12);
  const Eigen::Vector3d xi(0.7, -0.2, 1.3);
  EXPECT_LE((Pose2::Exp(xi).Log() - xi).norm(), 1e-12);
  // Embedding in SE(3) commutes with composition.
  ExpectPoseNear((A * B).ToPose3(), A.ToPose3() * B.ToPose3(), 1e-12, 1e-12);
  const Pose2 back = Pose2::FromPose3(A.ToPose3());
  EXPECT_NEAR(back.theta(), A.theta(), 1e-12);
}

TEST(Angles, NormalizeToHalfOpenInterval) {
  EXPECT_NEAR(NormalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(0.25), 0.25, 1e-15);
}

}  // namespace
}  // namespace headway::core
