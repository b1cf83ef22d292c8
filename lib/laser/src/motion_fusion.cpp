#include "motion_fusion.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace headway::laser::internal {

Eigen::Matrix3d StepCovariance(const core::Pose2& step, const MotionModelOptions& m) {
  const double d = step.translation().norm();
  const double st = m.translation_per_metre * d + m.translation_floor;
  const double sr =
      m.rotation_per_metre * d + m.rotation_per_radian * std::abs(step.theta()) + m.rotation_floor;
  return Eigen::Vector3d(st * st, st * st, sr * sr).asDiagonal();
}

Eigen::Matrix3d PropagateCovariance(const core::Pose2& prev, const Eigen::Matrix3d& P,
                                    const core::Pose2& step, const Eigen::Matrix3d& Q) {
  // p' = p + R(theta) t, theta' = theta + dtheta: F by the previous pose, G by the step.
  const double c = std::cos(prev.theta()), s = std::sin(prev.theta());
  const Eigen::Vector2d moved(c * step.x() - s * step.y(), s * step.x() + c * step.y());
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -moved.y();
  F(1, 2) = moved.x();
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.topLeftCorner<2, 2>() << c, -s, s, c;
  return F * P * F.transpose() + G * Q * G.transpose();
}

Eigen::Matrix3d Truncate(const Eigen::Matrix3d& L, const Eigen::Matrix3d& prior, bool& dropped) {
  // Generalised eigenvectors, V^T prior V = I, V^T L V = diag(lambda): lambda is how much more
  // L knows than the prior along each. L = prior V diag(lambda) V^T prior.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> eig(
      0.5 * (L + L.transpose()), 0.5 * (prior + prior.transpose()));
  if (eig.info() != Eigen::Success) {
    dropped = true;
    return Eigen::Matrix3d::Zero();
  }
  Eigen::Vector3d lambda = eig.eigenvalues();
  for (int i = 0; i < 3; ++i) {
    if (lambda(i) < 1.0) {
      lambda(i) = 0.0;
      dropped = true;
    }
  }
  const Eigen::Matrix3d PV = prior * eig.eigenvectors();
  const Eigen::Matrix3d kept = PV * lambda.asDiagonal() * PV.transpose();
  return 0.5 * (kept + kept.transpose());
}

Fusion FuseMatch(const core::Pose2& predicted, const Eigen::Matrix3d& predicted_covariance,
                 const core::Pose2& matched, const Eigen::Matrix3d& match_information, double gate,
                 const Eigen::Matrix3d* trusted_covariance) {
  Fusion out;
  out.pose = predicted;
  out.covariance = predicted_covariance;
  const Eigen::Matrix3d prior = predicted_covariance.inverse();
  // Where the match knows less than the prediction it is dropped (Zhang et al.'s solution
  // remapping): its weak, possibly biased pull there (a corridor's far wall ends, the search's
  // ridge) would add up over many matches. Likewise where it knows less than it is to be trusted
  // with, when that is given.
  Eigen::Matrix3d kept = Truncate(match_information, prior, out.degenerate);
  if (trusted_covariance) kept = Truncate(kept, trusted_covariance->inverse(), out.degenerate);
  out.information = kept;
  const Eigen::Matrix3d posterior = (prior + kept).inverse();
  const Eigen::Vector3d innovation(matched.x() - predicted.x(), matched.y() - predicted.y(),
                                   core::NormalizeAngle(matched.theta() - predicted.theta()));
  // (P + L^-1)^-1 = L - L (P^-1 + L)^-1 L, which needs no inverse of a singular L.
  const Eigen::Matrix3d S_inv = kept - kept * posterior * kept;
  out.chi2 = innovation.dot(S_inv * innovation);
  if (!(out.chi2 <= gate)) return out;
  const Eigen::Vector3d update = posterior * (kept * innovation);
  out.pose = core::Pose2(predicted.x() + update.x(), predicted.y() + update.y(),
                         predicted.theta() + update.z());
  out.covariance = posterior;
  out.accepted = true;
  return out;
}

Eigen::Matrix3d MatchInformation(const std::vector<Eigen::Vector2d>& points,
                                 const std::vector<Eigen::Vector2d>& normals, const Refined& m,
                                 double cap, const FrontEndOptions& f) {
  const Geometry g = MatchGeometry(points, normals, m.distance, m.gradient, m.pose,
                                   std::min(cap, 3.0 * f.point_sigma));
  if (g.inliers <= 0) return Eigen::Matrix3d::Zero();
  const double independent = std::min(1.0, f.effective_points / g.inliers);
  const Eigen::Matrix3d info = g.hessian * (independent / (f.point_sigma * f.point_sigma));
  return 0.5 * (info + info.transpose());
}

Eigen::Matrix3d InFrameOf(const core::Pose2& pose, const Eigen::Matrix3d& information) {
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A.topLeftCorner<2, 2>() << c, -s, s, c;
  return A.transpose() * information * A;
}

double SquaredWhitenedResidual(const core::Pose2& measured, const core::Pose2& from,
                               const core::Pose2& to, const Eigen::Matrix3d& information) {
  const core::Pose2 err = measured.Inverse() * (from.Inverse() * to);
  const Eigen::Vector3d v(err.x(), err.y(), err.theta());
  return v.dot(information * v);
}

Eigen::Matrix3d WithFloor(const Eigen::Matrix3d& L, const Eigen::Vector3d& floor) {
  const Eigen::Matrix3d out = L * (Eigen::Matrix3d::Identity() + floor.asDiagonal() * L).inverse();
  return 0.5 * (out + out.transpose());
}

Eigen::Matrix3d Information(double sigma_xy, double sigma_theta) {
  return Eigen::Vector3d(1.0 / (sigma_xy * sigma_xy), 1.0 / (sigma_xy * sigma_xy),
                         1.0 / (sigma_theta * sigma_theta))
      .asDiagonal();
}

}  // namespace headway::laser::internal
