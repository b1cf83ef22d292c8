#pragma once
// Rigid-body poses: SE(3) and SE(2) with exponential and logarithm maps.
//
// A pose named T_a_b maps points from frame b into frame a: p_a = T_a_b * p_b.
// Tangent vectors of SE(3) are ordered (translation rho, rotation phi), as g2o's information
// matrices are (translation first); metres and radians.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace headway::core {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

class Pose3 {
 public:
  Pose3() = default;
  Pose3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation);
  Pose3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

  static Pose3 Identity() { return {}; }
  // exp(xi^) for xi = (rho, phi).
  static Pose3 Exp(const Vector6d& xi);
  static Pose3 FromMatrix(const Eigen::Matrix4d& m);

  // ln(T)^v = (rho, phi), |phi| <= pi.
  Vector6d Log() const;
  Pose3 Inverse() const;
  Eigen::Matrix4d Matrix() const;

  const Eigen::Quaterniond& rotation() const { return q_; }
  const Eigen::Vector3d& translation() const { return t_; }
  Eigen::Matrix3d RotationMatrix() const { return q_.toRotationMatrix(); }
  // Rotation angle in [0, pi] radians.
  double Angle() const;
  // Ad(T) for xi = (rho, phi): T exp(xi) T^-1 = exp(Ad(T) xi); [[R, t^ R], [0, R]].
  Matrix6d Adjoint() const;

  Pose3 operator*(const Pose3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return q_ * p + t_; }

 private:
  Eigen::Quaterniond q_{Eigen::Quaterniond::Identity()};  // unit norm, w >= 0 not enforced
  Eigen::Vector3d t_{Eigen::Vector3d::Zero()};
};

// Interpolates between a (s = 0) and b (s = 1): linear in translation, slerp in rotation.
Pose3 Interpolate(const Pose3& a, const Pose3& b, double s);

// Information about the perturbation of T on the left, exp(d) T (ICP's and RANSAC's refinement,
// in the reference frame), as information about its perturbation on the right, T exp(d') (the
// frame of the pose graph's residual ln(T_ij^-1 T_i^-1 T_j)): d = Ad(T) d', so the information
// is Ad(T)^T left Ad(T).
Matrix6d RightPerturbationInformation(const Pose3& T, const Matrix6d& left);

// Planar pose (x, y in metres, theta in radians, normalised to (-pi, pi]).
class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double theta);

  // exp of the se(2) tangent (vx, vy, omega).
  static Pose2 Exp(const Eigen::Vector3d& xi);
  Eigen::Vector3d Log() const;
  Pose2 Inverse() const;
  Pose2 operator*(const Pose2& other) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;

  double x() const { return x_; }
  double y() const { return y_; }
  double theta() const { return theta_; }
  Eigen::Vector2d translation() const { return {x_, y_}; }

  // The planar pose embedded in SE(3) (rotation about z).
  Pose3 ToPose3() const;
  // Projection of a 3D pose onto the xy plane (yaw of its x axis).
  static Pose2 FromPose3(const Pose3& pose);

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double theta_ = 0.0;
};

// Wraps an angle to (-pi, pi].
double NormalizeAngle(double radians);
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);

}  // namespace headway::core
