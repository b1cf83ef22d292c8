#pragma once
// SE-Sync's isotropic weights from an edge's information matrix (SESync_utils.cpp):
// 3D: tau = 3 / trace(inv(I_tt)), kappa = 3 / (2 trace(inv(I_rr)));
// 2D: tau = 2 / trace(inv(I_tt)), kappa = I_thetatheta.

#include <Eigen/Dense>

#include "headway/core/pose.hpp"

namespace headway::backend::internal {

struct IsotropicWeight {
  double kappa = 1.0;
  double tau = 1.0;
};

inline IsotropicWeight IsotropicWeights(const core::Matrix6d& info) {
  return {3.0 / (2.0 * info.bottomRightCorner<3, 3>().inverse().trace()),
          3.0 / info.topLeftCorner<3, 3>().inverse().trace()};
}

inline IsotropicWeight IsotropicWeights(const Eigen::Matrix3d& info) {
  return {info(2, 2), 2.0 / info.topLeftCorner<2, 2>().inverse().trace()};
}

}  // namespace headway::backend::internal
