#include "se3_error.hpp"

#include <ceres/manifold.h>
#include <ceres/rotation.h>

#include <cmath>

namespace headway::backend::internal {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d W;
  W << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return W;
}

// J_l(phi)^-1 of SO(3) = I - W/2 + c W^2.
Eigen::Matrix3d InverseLeftJacobianSo3(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  double c;
  if (t2 < 1e-4) {
    c = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - std::sin(t) / (2.0 * t * (1.0 - std::cos(t)));
  }
  const Eigen::Matrix3d W = Skew(phi);
  return Eigen::Matrix3d::Identity() - 0.5 * W + c * W * W;
}

// Barfoot's Q(rho, phi), the upper-right block of SE(3)'s left Jacobian [[J, Q], [0, J]].
Eigen::Matrix3d LeftJacobianQ(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  double a, b, c;
  if (t2 < 1e-2) {
    a = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    b = 1.0 / 24.0 - t2 / 720.0 + t2 * t2 / 40320.0;
    c = 1.0 / 120.0 - t2 / 2520.0 + t2 * t2 / 120960.0;
  } else {
    const double t = std::sqrt(t2), s = std::sin(t), co = std::cos(t);
    a = (t - s) / (t2 * t);
    b = (0.5 * t2 + co - 1.0) / (t2 * t2);
    c = (2.0 * t - 3.0 * s + t * co) / (2.0 * t2 * t2 * t);
  }
  const Eigen::Matrix3d P = Skew(phi), Rh = Skew(rho);
  const Eigen::Matrix3d PR = P * Rh, RP = Rh * P, PRP = PR * P;
  return 0.5 * Rh + a * (PR + RP + PRP) + b * (P * PR + RP * P - 3.0 * PRP) +
         c * (PRP * P + P * PRP);
}

}  // namespace

core::Matrix6d InverseRightJacobianSe3(const Vector6d& xi) {
  // J_r(xi) = J_l(-xi); J_l^-1 = [[J^-1, -J^-1 Q J^-1], [0, J^-1]].
  const Eigen::Vector3d rho = -xi.head<3>(), phi = -xi.tail<3>();
  const Eigen::Matrix3d Ji = InverseLeftJacobianSo3(phi);
  core::Matrix6d out = core::Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = Ji;
  out.topRightCorner<3, 3>() = -Ji * LeftJacobianQ(rho, phi) * Ji;
  out.bottomRightCorner<3, 3>() = Ji;
  return out;
}

Se3EdgeCost::Se3EdgeCost(const core::Pose3& T_ij, const core::Matrix6d& sqrt_information)
    : q_ij_inv_(T_ij.rotation().conjugate()),
      R_ij_(T_ij.RotationMatrix()),
      t_ij_(T_ij.translation()),
      sqrt_info_(sqrt_information) {}

bool Se3EdgeCost::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> qi(parameters[0]), qj(parameters[1]);
  const Eigen::Map<const Eigen::Vector3d> ti(parameters[0] + 4), tj(parameters[1] + 4);
  const Eigen::Matrix3d Ri = qi.toRotationMatrix(), Rj = qj.toRotationMatrix();
  // E = T_ij^-1 T_i^-1 T_j.
  const Eigen::Quaterniond qe = q_ij_inv_ * (qi.conjugate() * qj);
  const Eigen::Vector3d te = R_ij_.transpose() * (Ri.transpose() * (tj - ti) - t_ij_);
  const double q_wxyz[4] = {qe.w(), qe.x(), qe.y(), qe.z()};
  Eigen::Vector3d phi;
  ceres::QuaternionToAngleAxis(q_wxyz, phi.data());
  Vector6d e;
  e << InverseLeftJacobianSo3(phi) * te, phi;
  Eigen::Map<Vector6d> r(residuals);
  r = sqrt_info_ * e;
  if (jacobians == nullptr) return true;

  // d e = J_r(e)^-1 (xi_j - Ad(T_j^-1 T_i) xi_i) for right perturbations T <- T exp(xi). Ceres's
  // manifold moves R <- Exp(2 dq) R and t <- t + dt, that is xi = (R^T dt, 2 R^T dq).
  const core::Matrix6d Jr_inv = InverseRightJacobianSe3(e);
  const Eigen::Matrix3d R_ji = Rj.transpose() * Ri;
  const Eigen::Vector3d t_ji = Rj.transpose() * (ti - tj);
  core::Matrix6d Ad = core::Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = R_ji;
  Ad.topRightCorner<3, 3>() = Skew(t_ji) * R_ji;
  Ad.bottomRightCorner<3, 3>() = R_ji;
  const core::Matrix6d d_xi[2] = {-sqrt_info_ * Jr_inv * Ad, sqrt_info_ * Jr_inv};
  const Eigen::Matrix3d* R[2] = {&Ri, &Rj};
  const ceres::EigenQuaternionManifold quaternion_manifold;
  for (int b = 0; b < 2; ++b) {
    if (jacobians[b] == nullptr) continue;
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobians[b]);
    const Eigen::Matrix<double, 6, 3> d_dq = 2.0 * d_xi[b].rightCols<3>() * R[b]->transpose();
    // Ambient quaternion columns: the tangent Jacobian times PlusJacobian^T / |q|^2, since
    // PlusJacobian^T PlusJacobian = |q|^2 I.
    Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
    quaternion_manifold.PlusJacobian(parameters[b], plus.data());
    const double q2 = Eigen::Map<const Eigen::Vector4d>(parameters[b]).squaredNorm();
    J.leftCols<4>() = d_dq * plus.transpose() / q2;
    J.rightCols<3>() = d_xi[b].leftCols<3>() * R[b]->transpose();
  }
  return true;
}

}  // namespace headway::backend::internal
