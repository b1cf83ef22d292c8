#include "headway/core/pose.hpp"

#include <cmath>

namespace headway::core {
namespace {

constexpr double kSmallAngle = 1e-10;

// Left Jacobian of SO(3) and its inverse, used to map between rho and t.
Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = Hat(phi);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d LeftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = Hat(phi);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  const double half = 0.5 * theta;
  const double coef = (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Eigen::Matrix3d::Identity() - 0.5 * W + coef * W * W;
}

Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double sin_half = q.vec().norm();
  if (sin_half < kSmallAngle) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  return q.vec() * (angle / sin_half);
}

Eigen::Quaterniond QuaternionExp(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  if (theta < kSmallAngle) {
    return Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(theta, phi / theta));
}

}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

double NormalizeAngle(double radians) {
  double a = std::fmod(radians + M_PI, 2.0 * M_PI);
  if (a <= 0) a += 2.0 * M_PI;
  return a - M_PI;
}

Pose3::Pose3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
    : q_(rotation.normalized()), t_(translation) {}

Pose3::Pose3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
    : q_(Eigen::Quaterniond(rotation).normalized()), t_(translation) {}

Pose3 Pose3::Exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return Pose3(QuaternionExp(phi), LeftJacobian(phi) * rho);
}

Pose3 Pose3::FromMatrix(const Eigen::Matrix4d& m) {
  return Pose3(Eigen::Matrix3d(m.topLeftCorner<3, 3>()), Eigen::Vector3d(m.topRightCorner<3, 1>()));
}

Vector6d Pose3::Log() const {
  const Eigen::Vector3d phi = QuaternionLog(q_);
  Vector6d xi;
  xi.head<3>() = LeftJacobianInverse(phi) * t_;
  xi.tail<3>() = phi;
  return xi;
}

Matrix6d Pose3::Adjoint() const {
  const Eigen::Matrix3d R = RotationMatrix();
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = Hat(t_) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

Matrix6d RightPerturbationInformation(const Pose3& T, const Matrix6d& left) {
  const Matrix6d A = T.Adjoint();
  const Matrix6d right = A.transpose() * left * A;
  return 0.5 * (right + right.transpose());
}

Pose3 Pose3::Inverse() const {
  const Eigen::Quaterniond qi = q_.conjugate();
  return Pose3(qi, -(qi * t_));
}

Eigen::Matrix4d Pose3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q_.toRotationMatrix();
  m.topRightCorner<3, 1>() = t_;
  return m;
}

double Pose3::Angle() const {
  // From the rotation matrix trace, as TUM's evaluate_rpe.py computes it.
  const double c = (RotationMatrix().trace() - 1.0) / 2.0;
  return std::acos(std::min(1.0, std::max(-1.0, c)));
}

Pose3 Pose3::operator*(const Pose3& other) const {
  return Pose3(q_ * other.q_, q_ * other.t_ + t_);
}

Pose3 Interpolate(const Pose3& a, const Pose3& b, double s) {
  return Pose3(a.rotation().slerp(s, b.rotation()),
               (1.0 - s) * a.translation() + s * b.translation());
}

Pose2::Pose2(double x, double y, double theta) : x_(x), y_(y), theta_(NormalizeAngle(theta)) {}

Pose2 Pose2::Exp(const Eigen::Vector3d& xi) {
  const double w = xi.z();
  double a, b;  // V = [a -b; b a]
  if (std::abs(w) < 1e-9) {
    a = 1.0 - w * w / 6.0;
    b = 0.5 * w;
  } else {
    a = std::sin(w) / w;
    b = (1.0 - std::cos(w)) / w;
  }
  return Pose2(a * xi.x() - b * xi.y(), b * xi.x() + a * xi.y(), w);
}

Eigen::Vector3d Pose2::Log() const {
  const double w = theta_;
  double a, b;
  if (std::abs(w) < 1e-9) {
    a = 1.0 - w * w / 6.0;
    b = 0.5 * w;
  } else {
    a = std::sin(w) / w;
    b = (1.0 - std::cos(w)) / w;
  }
  const double det = a * a + b * b;
  return {(a * x_ + b * y_) / det, (-b * x_ + a * y_) / det, w};
}

Pose2 Pose2::Inverse() const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  return Pose2(-c * x_ - s * y_, s * x_ - c * y_, -theta_);
}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  return Pose2(x_ + c * o.x_ - s * o.y_, y_ + s * o.x_ + c * o.y_, theta_ + o.theta_);
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  return {x_ + c * p.x() - s * p.y(), y_ + s * p.x() + c * p.y()};
}

Pose3 Pose2::ToPose3() const {
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(theta_, Eigen::Vector3d::UnitZ())),
               Eigen::Vector3d(x_, y_, 0.0));
}

Pose2 Pose2::FromPose3(const Pose3& pose) {
  const Eigen::Vector3d x_axis = pose.rotation() * Eigen::Vector3d::UnitX();
  return Pose2(pose.translation().x(), pose.translation().y(), std::atan2(x_axis.y(), x_axis.x()));
}

}  // namespace headway::core
