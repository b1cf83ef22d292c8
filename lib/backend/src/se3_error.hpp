#pragma once
// The SE(3) pose-graph edge error of the optimize stage with analytic Jacobians (internal).

#include <ceres/sized_cost_function.h>

#include "headway/core/pose.hpp"

namespace headway::backend::internal {

// r = S e, e = ln(T_ij^-1 T_i^-1 T_j)^v = (rho, phi) (translation first), S the upper-triangular
// square root of the edge's information. Parameter blocks: a pose each, quaternion (x, y, z, w)
// then translation, on Ceres's ProductManifold<EigenQuaternionManifold, EuclideanManifold<3>>.
// The Jacobians are exact: d e = J_r(e)^-1 (twist of the perturbation), J_r the right Jacobian
// of SE(3), given in the ambient coordinates such that Ceres's product with the manifold's
// PlusJacobian is the tangent Jacobian (the quaternion columns carry no radial part).
class Se3EdgeCost final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  Se3EdgeCost(const core::Pose3& T_ij, const core::Matrix6d& sqrt_information);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Quaterniond q_ij_inv_;
  Eigen::Matrix3d R_ij_;
  Eigen::Vector3d t_ij_;
  core::Matrix6d sqrt_info_;
};

// J_r(xi)^-1 of SE(3) at xi = (rho, phi): Barfoot's closed form, series for small angles.
core::Matrix6d InverseRightJacobianSe3(const Eigen::Matrix<double, 6, 1>& xi);

}  // namespace headway::backend::internal
