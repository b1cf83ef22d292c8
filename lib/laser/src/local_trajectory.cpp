#include "local_trajectory.hpp"

#include <fmt/printf.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "headway/laser/occupancy.hpp"
#include "motion_fusion.hpp"
#include "scan_evidence.hpp"

namespace headway::laser::internal {
namespace {

// Bytes the submaps may hold: max_memory_gb, or half the machine's physical memory.
double MemoryBudget(const SlamOptions& o) {
  return o.max_memory_gb > 0.0 ? o.max_memory_gb * 1e9
                               : 0.5 * static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                                     static_cast<double>(sysconf(_SC_PAGESIZE));
}

}  // namespace

std::vector<Eigen::Vector2d> MatchPoints(const core::LaserScan& scan, const SlamOptions& o) {
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!scan.IsReturn(i) || r < o.min_range || r > o.max_range) continue;
    points.emplace_back(r * std::cos(scan.Angle(i)), r * std::sin(scan.Angle(i)));
  }
  return points;
}

bool MovedEnough(const core::Pose2& moved, double seconds, const SlamOptions& o) {
  return moved.translation().norm() >= o.node_translation ||
         std::abs(moved.theta()) >= o.node_rotation || seconds >= o.node_seconds;
}

std::size_t CountOdometryNodes(const std::vector<core::LaserScan>& scans,
                               const std::vector<core::Pose2>& odometry, const SlamOptions& o) {
  std::size_t nodes = 0, last = 0;
  for (std::size_t k = 0; k < scans.size() && k < odometry.size(); ++k) {
    if (k > 0 && !MovedEnough(odometry[last].Inverse() * odometry[k],
                              scans[k].stamp - scans[last].stamp, o)) {
      continue;
    }
    ++nodes;
    last = k;
  }
  return nodes;
}

LocalTrajectory::LocalTrajectory(const SlamOptions& options, std::size_t scans, bool with_odometry,
                                 SlamStats* stats)
    : o_(options),
      fuse_(options.front_end.fuse == "true"),
      with_odometry_(with_odometry),
      match_nodes_only_(with_odometry && options.match_nodes_only == "true"),
      stats_(stats),
      motion_(with_odometry ? o_.front_end.odometry : o_.front_end.constant_velocity),
      weights_{1.0, options.translation_weight, options.rotation_weight,
               options.refine_distance_cap},
      cap_(options.refine_distance_cap > 0.0 ? options.refine_distance_cap : 0.3),
      budget_(MemoryBudget(options)),
      local_(scans),
      covariance_(scans, Eigen::Matrix3d::Zero()),
      node_of_(scans, -1),
      driven_(scans, 0.0),
      matched_heading_(scans, std::numeric_limits<double>::quiet_NaN()) {}

bool LocalTrajectory::MovedEnough(const core::Pose2& pose, double stamp) const {
  return internal::MovedEnough(local_[static_cast<std::size_t>(last_node_)].Inverse() * pose,
                               stamp - last_node_stamp_, o_);
}

void LocalTrajectory::Predict(std::size_t k, const core::Pose2* odometry_step) {
  const FrontEndOptions& fe = o_.front_end;
  core::Pose2 delta;
  if (odometry_step) {
    delta = *odometry_step;
    const double odometry_length = delta.translation().norm();
    // The odometry's heading bias as estimated so far, taken out of its step.
    if (fe.heading_bias)
      delta = core::Pose2(delta.x(), delta.y(), delta.theta() - heading_bias_ * odometry_length);
  } else if (k > 1) {
    delta = local_[k - 2].Inverse() * local_[k - 1];
  }
  const core::Pose2 predicted = local_[k - 1] * delta;
  const Eigen::Matrix3d Q = StepCovariance(delta, motion_);
  const Eigen::Matrix3d predicted_covariance =
      PropagateCovariance(local_[k - 1], covariance_[k - 1], delta, Q);
  chain_covariance_ = PropagateCovariance(chain_, chain_covariance_, delta, Q);
  chain_ = chain_ * delta;
  local_[k] = predicted;
  covariance_[k] = predicted_covariance;
}

Eigen::Matrix3d LocalTrajectory::MatchScan(std::size_t k, const core::Pose2* odometry_step,
                                           const std::vector<Eigen::Vector2d>& points,
                                           const std::vector<Eigen::Vector2d>& normals) {
  const FrontEndOptions& fe = o_.front_end;
  const core::Pose2 predicted = local_[k];
  const Eigen::Matrix3d predicted_covariance = covariance_[k];
  const ProbabilityGrid& grid = *active_.front()->grid;
  const Match coarse =
      CorrelativeSearch(grid, points, predicted, o_.search_linear, o_.search_angular);
  const Refined refined = RefineWithCeres(grid, points, coarse.pose, weights_);
  Eigen::Matrix3d match_information = Eigen::Matrix3d::Zero();
  if (fuse_) {
    match_information = MatchInformation(points, normals, refined, cap_, fe);
    const Fusion fused =
        FuseMatch(predicted, predicted_covariance, refined.pose, match_information, fe.gate);
    local_[k] = fused.pose;
    covariance_[k] = fused.covariance;
    match_information = fused.information;
    if (!fused.accepted) {
      match_information.setZero();
      ++stats_->scans_odometry;
    } else if (fused.degenerate) {
      ++stats_->scans_degenerate;
    } else {
      ++stats_->scans_matched;
    }
    if (fused.accepted) matched_heading_[k] = refined.pose.theta();
  } else {
    local_[k] = refined.pose;
    matched_heading_[k] = refined.pose.theta();
    ++stats_->scans_matched;
  }
  if (odometry_step && fe.heading_bias) {
    UpdateHeadingBias(k, *odometry_step, odometry_step->translation().norm());
  }
  score_sum_ += Score(grid, points, local_[k], grid.unknown());
  ++scored_;
  return match_information;
}

// Weighted least squares of the odometry's turn minus the matches' turn over the steps' lengths
// (r = b d + noise, each step weighted by the motion model's rotation variance), with the
// model's rotation_per_metre as the prior's standard deviation around 0. A step's residual is
// clipped at three of the model's standard deviations, so one wrong match moves it little.
void LocalTrajectory::UpdateHeadingBias(std::size_t k, const core::Pose2& odometry_step,
                                        double length) {
  if (k == 0 || std::isnan(matched_heading_[k]) || std::isnan(matched_heading_[k - 1])) return;
  const double sigma = std::sqrt(StepCovariance(odometry_step, motion_)(2, 2));
  const double turned = core::NormalizeAngle(matched_heading_[k] - matched_heading_[k - 1]);
  const double r =
      std::clamp(core::NormalizeAngle(odometry_step.theta() - turned), -3.0 * sigma, 3.0 * sigma);
  const double w = 1.0 / (sigma * sigma);
  bias_rd_ += w * r * length;
  bias_dd_ += w * length * length;
  const double prior = 1.0 / (motion_.rotation_per_metre * motion_.rotation_per_metre);
  heading_bias_ = bias_rd_ / (bias_dd_ + prior);
}

LocalTrajectory::Added LocalTrajectory::Add(std::size_t k, const core::LaserScan& scan,
                                            const core::Pose2* odometry_step) {
  const FrontEndOptions& fe = o_.front_end;
  Added added;
  const auto t_match = std::chrono::steady_clock::now();
  if (k > 0) Predict(k, odometry_step);
  // With match_nodes_only, a scan the prediction leaves short of a node is neither matched nor
  // a node: its returns are not needed.
  const bool unmatched =
      k > 0 && match_nodes_only_ && last_node_ >= 0 && !MovedEnough(local_[k], scan.stamp);
  Eigen::Matrix3d match_information = Eigen::Matrix3d::Zero();  // of local_[k], this scan's
  if (unmatched) {
    ++stats_->scans_unmatched;
  } else {
    added.points = MatchPoints(scan, o_);
    // Only the returns with a normal are matched: no grazing ones.
    if (fuse_) added.normals = KeepReturnsWithNormals(&added.points, scan.angle_increment, fe);
    if (k > 0) match_information = MatchScan(k, odometry_step, added.points, added.normals);
  }
  stats_->seconds_matching +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_match).count();
  if (k > 0)
    driven_[k] = driven_[k - 1] + (local_[k].translation() - local_[k - 1].translation()).norm();

  // Motion filter.
  if (last_node_ >= 0 && !MovedEnough(local_[k], scan.stamp)) {
    node_of_[k] = last_node_;
    return added;
  }
  added.is_node = true;
  const int id = static_cast<int>(k);
  node_of_[k] = id;
  if (last_node_ >= 0) {
    added.previous_node = last_node_;
    added.relative = local_[static_cast<std::size_t>(last_node_)].Inverse() * local_[k];
    added.information = Information(o_.odometry_sigma_xy, o_.odometry_sigma_theta);
    added.match_information = added.information;
    if (fuse_) {
      // The prediction's chain since the last node (its covariance in the edge residual's
      // frame, the new node's), and half this node's match: its error relative to the submap
      // is shared by the edges on either side.
      Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
      const double c = std::cos(chain_.theta()), s = std::sin(chain_.theta());
      A.topLeftCorner<2, 2>() << c, -s, s, c;
      const Eigen::Matrix3d odometry_part = (A.transpose() * chain_covariance_ * A).inverse();
      const Eigen::Vector3d floor(o_.odometry_sigma_xy * o_.odometry_sigma_xy,
                                  o_.odometry_sigma_xy * o_.odometry_sigma_xy,
                                  o_.odometry_sigma_theta * o_.odometry_sigma_theta);
      const Eigen::Matrix3d matched =
          WithFloor(0.5 * InFrameOf(local_[k], match_information), floor);
      const Eigen::Matrix3d information = odometry_part + matched;
      added.information = 0.5 * (information + information.transpose()).eval();
      added.match_information = 0.5 * (matched + matched.transpose()).eval();
    }
  }
  chain_ = core::Pose2();
  chain_covariance_.setZero();
  last_node_ = id;
  last_node_stamp_ = scan.stamp;
  Insert(k, scan);
  CheckMemory(k);
  return added;
}

// Into the active submaps; the oldest is finished when full, a new one started halfway.
void LocalTrajectory::Insert(std::size_t k, const core::LaserScan& scan) {
  auto start_submap = [&]() {
    auto s = std::make_unique<Submap>();
    s->grid = std::make_unique<ProbabilityGrid>(o_.resolution, o_.prob_hit, o_.prob_miss, 0.12,
                                                0.97, static_cast<float>(o_.unknown));
    active_.push_back(s.get());
    submaps_.push_back(std::move(s));
  };
  const int id = static_cast<int>(k);
  if (active_.empty()) start_submap();
  const ScanInMap in_local = ProjectScan(scan, local_[k], o_.max_range, o_.no_return_range);
  for (Submap* s : active_) {
    s->grid->Insert(in_local.origin, in_local.hits, in_local.clears);
    s->nodes.push_back(id);
  }
  if (static_cast<int>(active_.back()->nodes.size()) == o_.scans_per_submap / 2) start_submap();
  if (static_cast<int>(active_.front()->nodes.size()) < o_.scans_per_submap) return;
  Submap* done = active_.front();
  active_.erase(active_.begin());
  done->finished = true;
  done->grid->Finish();
  done->reference = done->nodes[done->nodes.size() / 2];
  for (int node : done->nodes) done->center += local_[static_cast<std::size_t>(node)].translation();
  done->center /= static_cast<double>(done->nodes.size());
  if (o_.loop_closure) {
    done->matcher = std::make_unique<BranchAndBoundMatcher>(*done->grid, o_.loop_levels,
                                                            static_cast<float>(o_.loop_unknown));
  }
  finished_bytes_ += done->grid->Bytes() + (done->matcher ? done->matcher->Bytes() : 0);
}

// Submaps that outgrow the budget mean the front end lost track (a runaway trajectory spreads
// each submap over hundreds of metres): stop with an error, not the machine's memory.
void LocalTrajectory::CheckMemory(std::size_t k) const {
  std::size_t bytes = finished_bytes_;
  for (const Submap* s : active_) bytes += s->grid->Bytes();
  if (static_cast<double>(bytes) <= budget_) return;
  Eigen::Vector2d lo = local_[0].translation(), hi = lo;
  for (std::size_t j = 0; j <= k; ++j) {
    lo = lo.cwiseMin(local_[j].translation());
    hi = hi.cwiseMax(local_[j].translation());
  }
  throw std::runtime_error(fmt::sprintf(
      "laser SLAM: the submaps need more than %.1f GB at scan %zu of %zu, whose path so far "
      "spans %.0f x %.0f m; the scan matcher has probably lost track (give an odometry prior, "
      "--odom) or raise grid.slam.max_memory_gb",
      budget_ / 1e9, k + 1, local_.size(), hi.x() - lo.x(), hi.y() - lo.y()));
}

}  // namespace headway::laser::internal
