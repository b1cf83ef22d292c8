#include "headway/laser/slam.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "headway/core/options.hpp"
#include "local_trajectory.hpp"
#include "loop_closure.hpp"
#include "pair_refinement.hpp"
#include "scan_evidence.hpp"

namespace headway::laser {

bool SlamOptions::IsValid(std::string* why) const {
  const SlamOptions& o = *this;
  core::OptionChecks need("laser SLAM option ");
  need(o.resolution > 0.005 && o.resolution <= 1.0, "resolution must be in (0.005, 1] m");
  need(o.max_range > o.min_range && o.min_range >= 0.0, "max_range must exceed min_range >= 0");
  need(o.scans_per_submap >= 2, "scans_per_submap must be >= 2");
  need(o.node_translation >= 0.0 && o.node_rotation >= 0.0 && o.node_seconds > 0.0,
       "node thresholds must be >= 0 (node_seconds > 0)");
  need(o.search_linear >= 0.0 && o.search_angular >= 0.0, "search windows must be >= 0");
  need(o.prob_hit > 0.5 && o.prob_hit < 1.0 && o.prob_miss > 0.0 && o.prob_miss < 0.5,
       "prob_hit must be in (0.5, 1) and prob_miss in (0, 0.5)");
  need(o.loop_every >= 1 && o.loop_levels >= 1 && o.loop_levels <= 12 && o.loop_points >= 10,
       "loop_every must be >= 1, loop_levels in [1, 12] and loop_points >= 10");
  need(o.loop_min_score > 0.0 && o.loop_min_score < 1.0, "loop_min_score must be in (0, 1)");
  need(o.loop_search_radius > 0.0 && o.loop_max_submaps >= 0,
       "loop_search_radius must be > 0 and loop_max_submaps >= 0");
  need(o.loop_linear_min > 0.0 && o.loop_linear >= o.loop_linear_min && o.loop_angular_min > 0.0 &&
           o.loop_angular >= o.loop_angular_min,
       "loop windows: loop_linear >= loop_linear_min > 0, loop_angular >= loop_angular_min > 0");
  need(o.loop_angular <= M_PI, "loop_angular must be at most pi");
  need(o.loop_linear_per_metre >= 0.0 && o.loop_angular_per_metre >= 0.0,
       "loop_linear_per_metre and loop_angular_per_metre must be >= 0");
  need(o.loop_unknown >= 0.0 && o.loop_unknown <= 1.0 && o.loop_min_overlap >= 0.0 &&
           o.loop_min_overlap <= 1.0,
       "loop_unknown and loop_min_overlap must be in [0, 1]");
  need(o.loop_confirm_nodes >= 0 && o.loop_consistency_xy > 0.0 && o.loop_consistency_theta > 0.0,
       "loop_confirm_nodes must be >= 0, loop_consistency_xy and _theta > 0");
  need(o.loop_reject_sigmas > 0.0, "loop_reject_sigmas must be > 0");
  need(o.optimize_every >= 1, "optimize_every must be >= 1");
  need(o.odometry_sigma_xy > 0 && o.odometry_sigma_theta > 0 && o.loop_sigma_xy > 0 &&
           o.loop_sigma_theta > 0 && o.loop_loss_scale > 0,
       "sigmas and loop_loss_scale must be > 0");
  need(o.threads >= 0, "threads must be >= 0");
  need(o.loop_loss == "huber" || o.loop_loss == "cauchy", "loop_loss must be huber or cauchy");
  const FrontEndOptions& f = o.front_end;
  need(
      o.match_nodes_only == "auto" || o.match_nodes_only == "true" || o.match_nodes_only == "false",
      "match_nodes_only must be auto, true or false");
  need(f.fuse == "auto" || f.fuse == "true" || f.fuse == "false",
       "front_end.fuse must be auto, true or false");
  need(f.fuse_auto_share > 0.0 && f.fuse_auto_share <= 1.0,
       "front_end.fuse_auto_share must be in (0, 1]");
  need(f.point_sigma > 0.0 && f.effective_points > 0.0 && f.gate > 0.0,
       "front_end.point_sigma, effective_points and gate must be > 0");
  need(f.max_incidence > 0.0 && f.max_incidence < 90.0,
       "front_end.max_incidence must be in (0, 90) degrees");
  need(std::isfinite(f.normal_fit_ratio) && f.normal_fit_ratio >= 0.0,
       "front_end.normal_fit_ratio must be >= 0 (0: every normal counts)");
  for (const MotionModelOptions* m : {&f.odometry, &f.constant_velocity}) {
    need(m->translation_per_metre >= 0.0 && m->rotation_per_metre >= 0.0 &&
             m->rotation_per_radian >= 0.0 && m->translation_floor > 0.0 && m->rotation_floor > 0.0,
         "front_end motion model: sigmas must be >= 0, floors > 0");
  }
  need(o.max_memory_gb >= 0.0, "max_memory_gb must be >= 0");
  const PairRefineOptions& r = o.refine;
  need(r.rounds >= 0 && r.max_pairs >= 0, "refine.rounds and refine.max_pairs must be >= 0");
  need(r.max_range > 0.0 && r.radius > 0.0 && r.match_distance > 0.0,
       "refine.max_range, refine.radius and refine.match_distance must be > 0");
  need(r.min_overlap >= 0.0 && r.min_overlap <= 1.0, "refine.min_overlap must be in [0, 1]");
  need(r.normal_radius > 0.0, "refine.normal_radius must be > 0");
  need(r.normal_neighbours >= 3 && r.normal_neighbours <= 1000,
       "refine.normal_neighbours must be in [3, 1000]");
  need(std::isfinite(r.max_normal_rms) && r.max_normal_rms >= 0.0,
       "refine.max_normal_rms must be >= 0 (0: no limit)");
  need(std::isfinite(r.normal_grow_rms) && r.normal_grow_rms >= 0.0,
       "refine.normal_grow_rms must be >= 0 (0: off)");
  need(r.max_rms > 0.0 && r.max_correction_xy > 0.0 && r.max_correction_theta > 0.0,
       "refine.max_rms and refine.max_correction_* must be > 0");
  need(r.sigma > 0.0 && r.effective_points > 0.0 && r.loss_scale > 0.0,
       "refine.sigma, refine.effective_points and refine.loss_scale must be > 0");
  need(std::isfinite(r.min_evidence_returns) && r.min_evidence_returns >= 0.0,
       "refine.min_evidence_returns must be >= 0 (0: every pair kept in full)");
  need(std::isfinite(r.step_evidence_returns) && r.step_evidence_returns >= 0.0,
       "refine.step_evidence_returns must be >= 0 (0: ICP steps in every direction)");
  return need.Passed(why);
}

SlamResult RunLaserSlam(const std::vector<core::LaserScan>& scans,
                        const std::vector<core::Pose2>* odometry, const SlamOptions& o,
                        const core::ProgressFn& progress) {
  core::RequireValid(o);
  if (odometry && odometry->size() != scans.size()) {
    throw std::invalid_argument("laser SLAM: odometry must have one pose per scan");
  }
  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  const auto t_start = Clock::now();
  SlamResult result;
  SlamStats& stats = result.stats;
  stats.scans = scans.size();
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::size_t n = scans.size();
  // front_end.fuse resolved: the front end and the loops see "true" or "false".
  SlamOptions resolved = o;
  if (o.front_end.fuse == "auto") {
    const internal::GeometryCensus census = internal::CountDegenerateScans(scans, o, threads);
    stats.scans_degenerate_geometry = census.degenerate;
    const bool corridor = static_cast<double>(census.degenerate) >=
                          o.front_end.fuse_auto_share * static_cast<double>(census.scans);
    resolved.front_end.fuse = odometry && census.scans > 0 && corridor ? "true" : "false";
  }
  stats.fused = resolved.front_end.fuse == "true";
  if (o.match_nodes_only == "auto") {
    bool dense = false;
    if (odometry) {
      stats.odometry_nodes = internal::CountOdometryNodes(scans, *odometry, o);
      dense = 2 * stats.odometry_nodes < n;
    }
    resolved.match_nodes_only = dense ? "true" : "false";
  }
  stats.matched_nodes_only = odometry && resolved.match_nodes_only == "true";
  internal::LocalTrajectory front(resolved, n, odometry != nullptr, &stats);
  internal::LoopCloser loops(resolved, threads, &stats);
  core::PoseGraph2& graph = result.graph;
  // Per node: the scan-match part of the information of its edge from the previous node.
  std::vector<Eigen::Matrix3d> match_information(n, Eigen::Matrix3d::Zero());
  for (std::size_t k = 0; k < n; ++k) {
    if (progress) progress(k + 1, n);
    core::Pose2 step;
    if (odometry && k > 0) step = (*odometry)[k - 1].Inverse() * (*odometry)[k];
    const internal::LocalTrajectory::Added added =
        front.Add(k, scans[k], odometry && k > 0 ? &step : nullptr);
    if (!added.is_node) continue;
    const int id = static_cast<int>(k);
    if (added.previous_node < 0) {
      graph.vertices[id] = front.local()[k];
      graph.fixed.insert(id);
    } else {
      graph.vertices[id] = graph.vertices.at(added.previous_node) * added.relative;
      graph.edges.push_back({added.previous_node, id, added.relative, added.information});
      match_information[static_cast<std::size_t>(id)] = added.match_information;
    }
    ++stats.nodes;
    loops.NodeAdded();
    if (o.loop_closure) loops.SearchIfDue(id, added.points, added.normals, front, &graph);
    if (loops.OptimizationDue(false)) loops.Optimize(front, &graph);
  }
  if (loops.OptimizationDue(true)) loops.Optimize(front, &graph);
  result.loops = loops.Loops();
  if (o.refine.enabled && o.refine.rounds > 0 && graph.vertices.size() > 1) {
    const auto t = Clock::now();
    SlamOptions near = o;  // the refinement matches only the nearer returns
    near.max_range = std::min(o.max_range, o.refine.max_range);
    std::vector<std::vector<Eigen::Vector2d>> node_points(n);
    for (const auto& [id, pose] : graph.vertices) {
      node_points[static_cast<std::size_t>(id)] =
          internal::MatchPoints(scans[static_cast<std::size_t>(id)], near);
    }
    internal::PairRefineResult refined = internal::RefineByScanPairs(
        graph, node_points, odometry, &match_information, o.front_end.odometry, o.refine, threads);
    graph = std::move(refined.graph);
    stats.refine_pairs = refined.pairs;
    stats.odometry_calibrated = refined.calibrated;
    stats.odometry_scale = refined.odometry_scale;
    stats.odometry_heading_per_metre = refined.odometry_heading_per_metre;
    stats.odometry_noise_share = refined.odometry_noise_share;
    stats.seconds_refining = seconds_since(t);
  }

  // Every scan hangs from its node by the front end's relative pose.
  const std::vector<core::Pose2>& local = front.local();
  result.poses.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int node = front.node_of()[k];
    if (node < 0) continue;
    result.poses[k] =
        graph.vertices.at(node) * (local[static_cast<std::size_t>(node)].Inverse() * local[k]);
  }
  stats.submaps = front.submaps().size();
  stats.odometry_heading_bias = front.heading_bias();
  stats.mean_match_score = front.mean_match_score();
  stats.seconds_total = seconds_since(t_start);
  return result;
}

}  // namespace headway::laser
