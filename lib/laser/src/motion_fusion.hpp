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
#include "scan_matching.hpp"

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

// L restricted to the directions where it exceeds `prior` (generalised eigenvalues of (L, prior)
// of at least one); `dropped` is set when some direction is dropped.
Eigen::Matrix3d Truncate(const Eigen::Matrix3d& L, const Eigen::Matrix3d& prior, bool& dropped);

// Fuses the prediction (pose, covariance) with a match (pose, information), the match only
// along the directions where it knows more than the prediction (and, when given, than
// `trusted_covariance`, the uncertainty the result will be trusted with): accepted when the
// innovation's chi2 there (at most 3 dof) is at most `gate`.
Fusion FuseMatch(const core::Pose2& predicted, const Eigen::Matrix3d& predicted_covariance,
                 const core::Pose2& matched, const Eigen::Matrix3d& match_information, double gate,
                 const Eigen::Matrix3d* trusted_covariance = nullptr);

// A match's information about the pose in the grid frame: the point-to-line Hessian of its
// inliers (within 3 point_sigma of a wall: a return farther off, a niche's side lying near a
// straight wall of the submap, is no evidence) for `point_sigma` per return, counted as at most
// `effective_points` independent ones. `cap`: the matcher's distance cap, metres.
Eigen::Matrix3d MatchInformation(const std::vector<Eigen::Vector2d>& points,
                                 const std::vector<Eigen::Vector2d>& normals, const Refined& m,
                                 double cap, const FrontEndOptions& f);

// Information about a pose in the grid frame (x, y, theta) as information about the error of a
// relative pose ending there (in that pose's own frame, as the pose graph's residual).
Eigen::Matrix3d InFrameOf(const core::Pose2& pose, const Eigen::Matrix3d& information);

// The squared whitened residual r^T information r of a relative pose `measured` (from's frame)
// against the poses `from` and `to`, r = log(measured^-1 from^-1 to) as (x, y, theta): chi-square
// with 3 degrees of freedom when the edge is consistent.
double SquaredWhitenedResidual(const core::Pose2& measured, const core::Pose2& from,
                               const core::Pose2& to, const Eigen::Matrix3d& information);

// (L^-1 + S)^-1 = L (I + S L)^-1: information `L` with the variances `floor` added, defined for a
// singular L (nothing known along some direction stays nothing).
Eigen::Matrix3d WithFloor(const Eigen::Matrix3d& L, const Eigen::Vector3d& floor);

// Diagonal information of independent x, y (metres) and theta (radians) deviations.
Eigen::Matrix3d Information(double sigma_xy, double sigma_theta);

}  // namespace headway::laser::internal
