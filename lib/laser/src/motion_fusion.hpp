#pragma once
// The front end's pose uncertainty between scan matches: the motion prediction (odometry, or
// constant velocity) with its covariance, fused with a scan-to-submap match by their
// information (a Kalman update in the submap frame). Along a direction the match does not
// constrain (the length of a featureless corridor: the Hessian of the match cost is flat there,
// Zhang, Kaess & Singh 2016) the prediction is kept; a match the prediction cannot explain (a
// Mahalanobis gate on the innovation) is refused and the scan is carried by the prediction.
//
// Frames and units: poses are T_submap_laser as (x, y, theta), metres and radians; covariances
// and informations are over the same three parameters, in the submap frame.

#include <Eigen/Core>

#include "headway/core/pose.hpp"
#include "headway/laser/slam.hpp"

namespace headway::laser::internal {

// Covariance of the motion step `step` (T_prev_curr) under `model`, in the previous pose's frame.
Eigen::Matrix3d StepCovariance(const core::Pose2& step, const MotionModelOptions& model);

// Covariance of prev * step, from prev's covariance `P` (submap frame) and the step's `Q` (frame
// of prev).
Eigen::Matrix3d PropagateCovariance(const core::Pose2& prev, const Eigen::Matrix3d& P,
                                    const core::Pose2& step, const Eigen::Matrix3d& Q);

struct Fusion {
  core::Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double chi2 = 0.0;        // Mahalanobis distance squared of the match from the prediction
  bool accepted = false;    // false: the match failed the gate; pose and covariance predicted
  bool degenerate = false;  // along some direction the prediction is surer than the match
  // The match's information kept: none along the directions where it knew less than the
  // prediction (submap frame).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
};

// Fuses the prediction (pose, covariance) with a match (pose, information), the match only
// along the directions where it knows more than the prediction (and, when given, than
// `trusted_covariance`, the uncertainty the result will be trusted with): accepted when the
// innovation's chi2 there (at most 3 dof) is at most `gate`.
Fusion FuseMatch(const core::Pose2& predicted, const Eigen::Matrix3d& predicted_covariance,
                 const core::Pose2& matched, const Eigen::Matrix3d& match_information, double gate,
                 const Eigen::Matrix3d* trusted_covariance = nullptr);

}  // namespace headway::laser::internal
