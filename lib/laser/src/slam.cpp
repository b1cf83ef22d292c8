#include "headway/laser/slam.hpp"

#include <fmt/printf.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>

#include "graph_options.hpp"
#include "headway/backend/optimize.hpp"
#include "headway/core/options.hpp"
#include "headway/laser/occupancy.hpp"
#include "motion_fusion.hpp"
#include "pair_refinement.hpp"
#include "probability_grid.hpp"
#include "scan_matching.hpp"

namespace headway::laser {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

struct Submap {
  std::unique_ptr<internal::ProbabilityGrid> grid;
  std::vector<int> nodes;  // scan indices inserted
  bool finished = false;
  std::unique_ptr<internal::BranchAndBoundMatcher> matcher;  // once finished
  int reference = -1;                                        // middle node, the loop edges' origin
  Eigen::Vector2d center{0.0, 0.0};                          // mean node position, local frame
  // Path length (m) up to the newest node tied to this submap by a loop that survived an
  // optimisation; -1 before any. The search window grows with the path driven since then.
  double anchored_driven = -1.0;
};

// Returns within range, laser frame, for matching.
std::vector<Eigen::Vector2d> MatchPoints(const core::LaserScan& scan, const SlamOptions& o) {
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!scan.IsReturn(i) || r < o.min_range || r > o.max_range) continue;
    points.emplace_back(r * std::cos(scan.Angle(i)), r * std::sin(scan.Angle(i)));
  }
  return points;
}

// A match's information about the pose in the grid frame: the point-to-line Hessian of its
// inliers (within 3 point_sigma of a wall: a return farther off, a niche's side lying near a
// straight wall of the submap, is no evidence) for `point_sigma` per return, counted as at most
// `effective_points` independent ones.
Eigen::Matrix3d MatchInformation(const std::vector<Eigen::Vector2d>& points,
                                 const std::vector<Eigen::Vector2d>& normals,
                                 const internal::Refined& m, double cap, const FrontEndOptions& f) {
  const internal::Geometry g = internal::MatchGeometry(points, normals, m.distance, m.gradient,
                                                       m.pose, std::min(cap, 3.0 * f.point_sigma));
  if (g.inliers <= 0) return Eigen::Matrix3d::Zero();
  const double independent = std::min(1.0, f.effective_points / g.inliers);
  const Eigen::Matrix3d info = g.hessian * (independent / (f.point_sigma * f.point_sigma));
  return 0.5 * (info + info.transpose());
}

// Information about a pose in the grid frame (x, y, theta) as information about the error of a
// relative pose ending there (in that pose's own frame, as the pose graph's residual).
Eigen::Matrix3d InFrameOf(const core::Pose2& pose, const Eigen::Matrix3d& information) {
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  A.topLeftCorner<2, 2>() << c, -s, s, c;
  return A.transpose() * information * A;
}

// (L^-1 + S)^-1 = L (I + S L)^-1: information `L` with the variances `floor` added, defined for a
// singular L (nothing known along some direction stays nothing).
Eigen::Matrix3d WithFloor(const Eigen::Matrix3d& L, const Eigen::Vector3d& floor) {
  const Eigen::Matrix3d out = L * (Eigen::Matrix3d::Identity() + floor.asDiagonal() * L).inverse();
  return 0.5 * (out + out.transpose());
}

Eigen::Matrix3d Information(double sigma_xy, double sigma_theta) {
  return Eigen::Vector3d(1.0 / (sigma_xy * sigma_xy), 1.0 / (sigma_xy * sigma_xy),
                         1.0 / (sigma_theta * sigma_theta))
      .asDiagonal();
}

}  // namespace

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
  need(o.optimize_every >= 1, "optimize_every must be >= 1");
  need(o.odometry_sigma_xy > 0 && o.odometry_sigma_theta > 0 && o.loop_sigma_xy > 0 &&
           o.loop_sigma_theta > 0 && o.loop_loss_scale > 0,
       "sigmas and loop_loss_scale must be > 0");
  need(o.threads >= 0, "threads must be >= 0");
  need(o.loop_loss == "huber" || o.loop_loss == "cauchy", "loop_loss must be huber or cauchy");
  const FrontEndOptions& f = o.front_end;
  need(f.point_sigma > 0.0 && f.effective_points > 0.0 && f.gate > 0.0,
       "front_end.point_sigma, effective_points and gate must be > 0");
  need(f.max_incidence > 0.0 && f.max_incidence < 90.0,
       "front_end.max_incidence must be in (0, 90) degrees");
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
  need(r.max_rms > 0.0 && r.max_correction_xy > 0.0 && r.max_correction_theta > 0.0,
       "refine.max_rms and refine.max_correction_* must be > 0");
  need(r.sigma > 0.0 && r.effective_points > 0.0 && r.loss_scale > 0.0,
       "refine.sigma, refine.effective_points and refine.loss_scale must be > 0");
  return need.Passed(why);
}

SlamResult RunLaserSlam(const std::vector<core::LaserScan>& scans,
                        const std::vector<core::Pose2>* odometry, const SlamOptions& o,
                        const core::ProgressFn& progress) {
  core::RequireValid(o);
  if (odometry && odometry->size() != scans.size()) {
    throw std::invalid_argument("laser SLAM: odometry must have one pose per scan");
  }
  const auto t_start = Clock::now();
  SlamResult result;
  SlamStats& stats = result.stats;
  stats.scans = scans.size();
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::size_t n = scans.size();
  std::vector<core::Pose2> local(n);   // front-end poses, local frame
  std::vector<int> node_of(n, -1);     // the node each scan hangs from
  std::vector<double> driven(n, 0.0);  // path length of the front end up to each scan, metres
  std::vector<std::unique_ptr<Submap>> submaps;
  std::vector<Submap*> active;
  core::PoseGraph2& graph = result.graph;
  int last_node = -1;
  std::size_t nodes_since_opt = 0, loops_since_opt = 0;
  double score_sum = 0.0;
  std::size_t scored = 0;
  std::size_t finished_bytes = 0;  // held by finished submaps and their matchers
  const double budget = o.max_memory_gb > 0.0 ? o.max_memory_gb * 1e9
                                              : 0.5 * static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                                                    static_cast<double>(sysconf(_SC_PAGESIZE));
  const internal::RefineWeights weights{1.0, o.translation_weight, o.rotation_weight,
                                        o.refine_distance_cap};
  const backend::OptimizeOptions opt = internal::GraphOptions(
      o.loop_loss_scale, o.loop_loss == "huber" ? backend::Loss::kHuber : backend::Loss::kCauchy);
  const double cap = o.refine_distance_cap > 0.0 ? o.refine_distance_cap : 0.3;  // as the matcher

  auto new_submap = [&]() {
    auto s = std::make_unique<Submap>();
    s->grid = std::make_unique<internal::ProbabilityGrid>(
        o.resolution, o.prob_hit, o.prob_miss, 0.12, 0.97, static_cast<float>(o.unknown));
    active.push_back(s.get());
    submaps.push_back(std::move(s));
  };
  // Loop candidates awaiting confirmation: the edge and the correction it implies.
  struct Pending {
    core::Edge2 edge;
    core::Pose2 correction;  // predicted pose in the submap^-1 * found pose
    bool accepted = false;
  };
  std::vector<Pending> pending;
  std::set<std::pair<int, int>> loop_edges;  // (from, to) of the loop edges in the graph
  auto consistent = [&](const core::Pose2& a, const core::Pose2& b) {
    const core::Pose2 d = a.Inverse() * b;
    return d.translation().norm() <= o.loop_consistency_xy &&
           std::abs(d.theta()) <= o.loop_consistency_theta;
  };
  auto accept = [&](Pending& p) {
    if (p.accepted) return;
    p.accepted = true;
    if (!loop_edges.insert({p.edge.from, p.edge.to}).second) return;
    graph.edges.push_back(p.edge);
    ++stats.loops;
    ++loops_since_opt;
  };
  auto optimize = [&]() {
    const auto t = Clock::now();
    for (int round = 0; round < 3; ++round) {
      graph = backend::OptimizePoseGraph(graph, opt).graph;
      ++stats.optimizations;
      // Loops that disagree with the optimised graph are dropped.
      const std::size_t before = graph.edges.size();
      graph.edges.erase(
          std::remove_if(graph.edges.begin(), graph.edges.end(),
                         [&](const core::Edge2& e) {
                           if (!loop_edges.count({e.from, e.to})) return false;
                           const core::Pose2 err =
                               e.T_from_to.Inverse() *
                               (graph.vertices.at(e.from).Inverse() * graph.vertices.at(e.to));
                           const Eigen::Vector3d v(err.x(), err.y(), err.theta());
                           const double r = std::sqrt(v.dot(e.information * v));
                           if (r <= o.loop_reject_sigmas) return false;
                           loop_edges.erase({e.from, e.to});
                           ++stats.loops_rejected;
                           return true;
                         }),
          graph.edges.end());
      if (graph.edges.size() == before) break;
    }
    // Each submap's newest kept loop: from there on the graph places nodes relative to the
    // submap as well as the loop did, and only the path driven since adds uncertainty.
    std::unordered_map<int, Submap*> by_reference;
    for (const auto& s : submaps) {
      if (s->finished) by_reference[s->reference] = s.get();
    }
    for (const auto& e : graph.edges) {
      if (!loop_edges.count({e.from, e.to})) continue;
      const auto it = by_reference.find(e.from);
      if (it == by_reference.end()) continue;
      it->second->anchored_driven =
          std::max(it->second->anchored_driven, driven[static_cast<std::size_t>(e.to)]);
    }
    stats.seconds_optimizing += Seconds(t);
    nodes_since_opt = loops_since_opt = 0;
    pending.clear();  // corrections were relative to the estimate before this optimisation
  };
  // Submap j's local frame in the map frame, through its reference node.
  auto submap_to_map = [&](const Submap& s) {
    return graph.vertices.at(s.reference) * local[static_cast<std::size_t>(s.reference)].Inverse();
  };

  const FrontEndOptions& fe = o.front_end;
  const MotionModelOptions& motion = odometry ? fe.odometry : fe.constant_velocity;
  std::vector<Eigen::Matrix3d> covariance(n, Eigen::Matrix3d::Zero());  // of local[k]
  // The relative pose from the last node to the current scan, by the prediction's steps, and its
  // covariance in the last node's frame: the odometry part of the next node edge.
  core::Pose2 chain;
  Eigen::Matrix3d chain_covariance = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    if (progress) progress(k + 1, n);
    const core::LaserScan& scan = scans[k];
    std::vector<Eigen::Vector2d> points = MatchPoints(scan, o);
    std::vector<Eigen::Vector2d> normals;
    if (fe.fuse) {
      // Only the returns with a normal are matched: no grazing ones.
      const std::vector<Eigen::Vector2d> all_normals =
          internal::ScanNormals(points, scan.angle_increment, fe.max_incidence * M_PI / 180.0);
      std::size_t kept = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if (all_normals[i].x() == 0.0 && all_normals[i].y() == 0.0) continue;
        points[kept] = points[i];
        normals.push_back(all_normals[i]);
        ++kept;
      }
      points.resize(kept);
    }
    const auto t_match = Clock::now();
    Eigen::Matrix3d match_information = Eigen::Matrix3d::Zero();  // of local[k], this scan's
    if (k > 0) {
      core::Pose2 delta;
      if (odometry) {
        delta = (*odometry)[k - 1].Inverse() * (*odometry)[k];
      } else if (k > 1) {
        delta = local[k - 2].Inverse() * local[k - 1];
      }
      const core::Pose2 predicted = local[k - 1] * delta;
      const Eigen::Matrix3d Q = internal::StepCovariance(delta, motion);
      const Eigen::Matrix3d predicted_covariance =
          internal::PropagateCovariance(local[k - 1], covariance[k - 1], delta, Q);
      chain_covariance = internal::PropagateCovariance(chain, chain_covariance, delta, Q);
      chain = chain * delta;
      bool match = true;
      if (odometry && o.match_nodes_only && last_node >= 0) {
        const core::Pose2 moved = local[static_cast<std::size_t>(last_node)].Inverse() * predicted;
        match = moved.translation().norm() >= o.node_translation ||
                std::abs(moved.theta()) >= o.node_rotation ||
                scan.stamp - scans[static_cast<std::size_t>(last_node)].stamp >= o.node_seconds;
      }
      local[k] = predicted;
      covariance[k] = predicted_covariance;
      if (match) {
        const internal::ProbabilityGrid& grid = *active.front()->grid;
        const internal::Match coarse =
            internal::CorrelativeSearch(grid, points, predicted, o.search_linear, o.search_angular);
        const internal::Refined refined =
            internal::RefineWithCeres(grid, points, coarse.pose, weights);
        if (fe.fuse) {
          match_information = MatchInformation(points, normals, refined, cap, fe);
          const internal::Fusion fused = internal::FuseMatch(
              predicted, predicted_covariance, refined.pose, match_information, fe.gate);
          local[k] = fused.pose;
          covariance[k] = fused.covariance;
          match_information = fused.information;
          if (!fused.accepted) {
            match_information.setZero();
            ++stats.scans_odometry;
          } else if (fused.degenerate) {
            ++stats.scans_degenerate;
          } else {
            ++stats.scans_matched;
          }
        } else {
          local[k] = refined.pose;
          ++stats.scans_matched;
        }
        score_sum += internal::Score(grid, points, local[k], grid.unknown());
        ++scored;
      } else {
        ++stats.scans_unmatched;
      }
    }
    stats.seconds_matching += Seconds(t_match);
    if (k > 0)
      driven[k] = driven[k - 1] + (local[k].translation() - local[k - 1].translation()).norm();

    // Motion filter.
    bool is_node = last_node < 0;
    if (!is_node) {
      const core::Pose2 moved = local[static_cast<std::size_t>(last_node)].Inverse() * local[k];
      is_node = moved.translation().norm() >= o.node_translation ||
                std::abs(moved.theta()) >= o.node_rotation ||
                scan.stamp - scans[static_cast<std::size_t>(last_node)].stamp >= o.node_seconds;
    }
    if (!is_node) {
      node_of[k] = last_node;
      continue;
    }
    const int id = static_cast<int>(k);
    node_of[k] = id;
    if (last_node < 0) {
      graph.vertices[id] = local[k];
      graph.fixed.insert(id);
    } else {
      const core::Pose2 rel = local[static_cast<std::size_t>(last_node)].Inverse() * local[k];
      graph.vertices[id] = graph.vertices.at(last_node) * rel;
      Eigen::Matrix3d information = Information(o.odometry_sigma_xy, o.odometry_sigma_theta);
      if (fe.fuse) {
        // The prediction's chain since the last node (its covariance in the edge residual's
        // frame, the new node's), and half this node's match: its error relative to the submap
        // is shared by the edges on either side.
        Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
        const double c = std::cos(chain.theta()), s = std::sin(chain.theta());
        A.topLeftCorner<2, 2>() << c, -s, s, c;
        const Eigen::Matrix3d odometry_part = (A.transpose() * chain_covariance * A).inverse();
        const Eigen::Vector3d floor(o.odometry_sigma_xy * o.odometry_sigma_xy,
                                    o.odometry_sigma_xy * o.odometry_sigma_xy,
                                    o.odometry_sigma_theta * o.odometry_sigma_theta);
        information =
            odometry_part + WithFloor(0.5 * InFrameOf(local[k], match_information), floor);
        information = 0.5 * (information + information.transpose()).eval();
      }
      graph.edges.push_back({last_node, id, rel, information});
    }
    chain = core::Pose2();
    chain_covariance.setZero();
    last_node = id;
    ++stats.nodes;
    ++nodes_since_opt;

    // Insert into the active submaps; finish the oldest when full, start one halfway.
    if (active.empty()) new_submap();
    const ScanInMap in_local = ProjectScan(scan, local[k], o.max_range, o.no_return_range);
    for (Submap* s : active) {
      s->grid->Insert(in_local.origin, in_local.hits, in_local.clears);
      s->nodes.push_back(id);
    }
    if (static_cast<int>(active.back()->nodes.size()) == o.scans_per_submap / 2) new_submap();
    if (static_cast<int>(active.front()->nodes.size()) >= o.scans_per_submap) {
      Submap* done = active.front();
      active.erase(active.begin());
      done->finished = true;
      done->grid->Finish();
      done->reference = done->nodes[done->nodes.size() / 2];
      for (int node : done->nodes)
        done->center += local[static_cast<std::size_t>(node)].translation();
      done->center /= static_cast<double>(done->nodes.size());
      if (o.loop_closure) {
        done->matcher = std::make_unique<internal::BranchAndBoundMatcher>(
            *done->grid, o.loop_levels, static_cast<float>(o.loop_unknown));
      }
      finished_bytes += done->grid->Bytes() + (done->matcher ? done->matcher->Bytes() : 0);
    }
    // Submaps that outgrow the budget mean the front end lost track (a runaway trajectory
    // spreads each submap over hundreds of metres): stop with an error, not the machine's memory.
    std::size_t bytes = finished_bytes;
    for (const Submap* s : active) bytes += s->grid->Bytes();
    if (static_cast<double>(bytes) > budget) {
      Eigen::Vector2d lo = local[0].translation(), hi = lo;
      for (std::size_t j = 0; j <= k; ++j) {
        lo = lo.cwiseMin(local[j].translation());
        hi = hi.cwiseMax(local[j].translation());
      }
      const std::string what = fmt::sprintf(
          "laser SLAM: the submaps need more than %.1f GB at scan %zu of %zu, whose path "
          "so far spans %.0f x %.0f m; the scan matcher has probably lost track (give an "
          "odometry prior, --odom) or raise grid.slam.max_memory_gb",
          budget / 1e9, k + 1, n, hi.x() - lo.x(), hi.y() - lo.y());
      throw std::runtime_error(what);
    }

    // Loop closure against finished submaps near the node.
    if (o.loop_closure && stats.nodes % static_cast<std::size_t>(o.loop_every) == 0) {
      const auto t_loop = Clock::now();
      // Finished submaps within the radius, at most loop_max_submaps of them, the nearest by
      // centre (ties by age); searched in the order they were built.
      struct Near {
        Submap* submap;
        core::Pose2 in_submap;  // the node's pose in the submap's local frame
        double distance;        // from the submap's centre, metres
      };
      std::vector<Near> near;
      for (const auto& s : submaps) {
        if (!s->finished || !s->matcher) continue;
        // Not against the submaps the node's own recent trajectory just built.
        if (id - s->nodes.back() < o.scans_per_submap) continue;
        const core::Pose2 in_submap = submap_to_map(*s).Inverse() * graph.vertices.at(id);
        const double distance = (in_submap.translation() - s->center).norm();
        if (distance <= o.loop_search_radius) near.push_back({s.get(), in_submap, distance});
      }
      if (o.loop_max_submaps > 0 && static_cast<int>(near.size()) > o.loop_max_submaps) {
        std::stable_sort(near.begin(), near.end(),
                         [](const Near& a, const Near& b) { return a.distance < b.distance; });
        near.resize(static_cast<std::size_t>(o.loop_max_submaps));
        std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) {
          return a.submap->reference < b.submap->reference;
        });
      }
      std::vector<Submap*> candidates;
      std::vector<core::Pose2> centers;
      std::vector<Eigen::Vector2d> windows;  // linear, angular
      for (const Near& n : near) {
        candidates.push_back(n.submap);
        centers.push_back(n.in_submap);
        const double d = driven[k] - std::max(driven[static_cast<std::size_t>(n.submap->reference)],
                                              n.submap->anchored_driven);
        windows.emplace_back(
            std::clamp(o.loop_linear_per_metre * d, o.loop_linear_min, o.loop_linear),
            std::clamp(o.loop_angular_per_metre * d, o.loop_angular_min, o.loop_angular));
      }
      // Branch and bound on at most loop_points points (every n-th), refinement on all.
      std::vector<Eigen::Vector2d> sparse;
      const std::size_t every = std::max<std::size_t>(
          1, (points.size() + o.loop_points - 1) / std::max(1, o.loop_points));
      for (std::size_t i = 0; i < points.size(); i += every) sparse.push_back(points[i]);
      std::vector<internal::Match> found(candidates.size());
      std::vector<Eigen::Matrix3d> loop_information(candidates.size(), Eigen::Matrix3d::Zero());
      std::atomic<std::size_t> next{0};
      std::vector<std::thread> pool;
      const int workers = std::min<int>(threads, static_cast<int>(candidates.size()));
      for (int w = 0; w < workers; ++w) {
        pool.emplace_back([&]() {
          for (std::size_t i = next++; i < candidates.size(); i = next++) {
            const Submap& s = *candidates[i];
            internal::Match m = s.matcher->Search(sparse, centers[i], windows[i].x(),
                                                  windows[i].y(), o.loop_min_score);
            if (m.score > 0.0) {
              const internal::Refined refined =
                  internal::RefineWithCeres(*s.grid, points, m.pose, weights);
              m.pose = refined.pose;
              if (fe.fuse)
                loop_information[i] = MatchInformation(points, normals, refined, cap, fe);
              m.score =
                  internal::Score(*s.grid, points, m.pose, static_cast<float>(o.loop_unknown));
              const Eigen::Vector2i at = s.grid->CellOf(m.pose.translation());
              const float here = s.grid->AtOr(at.x(), at.y(), 1.0f);
              const double known = internal::KnownFraction(*s.grid, points, m.pose);
              if (here >= 0.5f || known < o.loop_min_overlap) {
                m.score = 0.0;
              }
            }
            found[i] = m;
          }
        });
      }
      for (auto& t : pool) t.join();
      stats.loop_searches += candidates.size();
      // Drop candidates too old to confirm anything.
      pending.erase(std::remove_if(pending.begin(), pending.end(),
                                   [&](const Pending& p) {
                                     return !p.accepted && stats.nodes > 0 &&
                                            id - p.edge.to > o.loop_confirm_nodes *
                                                                 std::max(1, o.loop_every) * 4;
                                   }),
                    pending.end());
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (found[i].score < o.loop_min_score) continue;
        ++stats.loop_candidates;
        const Submap& s = *candidates[i];
        core::Pose2 measured = found[i].pose;
        Eigen::Matrix3d information = Information(o.loop_sigma_xy, o.loop_sigma_theta);
        if (fe.fuse) {
          // The search window is three standard deviations of the drift since the submap was
          // anchored: a prior on where the node lies in the submap. Fused with the match by its
          // information, a loop keeps the prior along what the scan does not constrain (along a
          // corridor's length it says nothing), and is refused when the drift cannot explain it.
          const double sl = windows[i].x() / 3.0, sa = windows[i].y() / 3.0;
          const Eigen::Matrix3d prior = Eigen::Vector3d(sl * sl, sl * sl, sa * sa).asDiagonal();
          // A loop edge is trusted to loop_sigma_*: it keeps only the directions the match pins
          // at least that well (a niche far down a corridor pins its length only loosely).
          const Eigen::Matrix3d trusted =
              Eigen::Vector3d(o.loop_sigma_xy * o.loop_sigma_xy, o.loop_sigma_xy * o.loop_sigma_xy,
                              o.loop_sigma_theta * o.loop_sigma_theta)
                  .asDiagonal();
          const internal::Fusion fused = internal::FuseMatch(
              centers[i], prior, found[i].pose, loop_information[i], fe.gate, &trusted);
          // Refused by the gate, or pinning nothing well enough to be kept: no loop.
          if (!fused.accepted || !(fused.information.cwiseAbs().maxCoeff() > 0.0)) {
            ++stats.loops_gated;
            continue;
          }
          // An optimum on the window's edge along a direction the match is trusted in is no
          // verified peak: the score still rose toward the outside (a corridor's ridge, a place
          // that aliases), and where it stopped is the window's doing.
          const Eigen::Vector2d moved = found[i].pose.translation() - centers[i].translation();
          const double edge = windows[i].x() - o.resolution;
          const bool on_edge =
              (std::abs(moved.x()) >= edge && fused.information(0, 0) > prior.inverse()(0, 0)) ||
              (std::abs(moved.y()) >= edge && fused.information(1, 1) > prior.inverse()(1, 1)) ||
              (std::abs(core::NormalizeAngle(found[i].pose.theta() - centers[i].theta())) >=
                   0.95 * windows[i].y() &&
               fused.information(2, 2) > prior.inverse()(2, 2));
          if (on_edge) {
            ++stats.loops_on_edge;
            continue;
          }
          measured = fused.pose;
          // No surer than loop_sigma_* along what the match constrains.
          information = WithFloor(
              InFrameOf(measured, fused.information),
              Eigen::Vector3d(o.loop_sigma_xy * o.loop_sigma_xy, o.loop_sigma_xy * o.loop_sigma_xy,
                              o.loop_sigma_theta * o.loop_sigma_theta));
        }
        Pending p;
        p.edge = {s.reference, id,
                  local[static_cast<std::size_t>(s.reference)].Inverse() * measured, information};
        p.correction = centers[i].Inverse() * measured;
        bool confirmed = false;
        for (Pending& q : pending) {
          if (q.edge.to != id && consistent(q.correction, p.correction)) {
            confirmed = true;
            accept(q);
          }
        }
        pending.push_back(p);
        if (confirmed) accept(pending.back());
      }
      stats.seconds_loops += Seconds(t_loop);
    }
    if (loops_since_opt > 0 && nodes_since_opt >= static_cast<std::size_t>(o.optimize_every)) {
      optimize();
    }
  }
  if (loops_since_opt > 0) optimize();
  result.loops.assign(loop_edges.begin(), loop_edges.end());
  if (o.refine.enabled && o.refine.rounds > 0 && graph.vertices.size() > 1) {
    const auto t = Clock::now();
    SlamOptions near = o;  // the refinement matches only the nearer returns
    near.max_range = std::min(o.max_range, o.refine.max_range);
    std::vector<std::vector<Eigen::Vector2d>> node_points(n);
    for (const auto& [id, pose] : graph.vertices) {
      node_points[static_cast<std::size_t>(id)] =
          MatchPoints(scans[static_cast<std::size_t>(id)], near);
    }
    internal::PairRefineResult refined =
        internal::RefineByScanPairs(graph, node_points, o.refine, threads);
    graph = std::move(refined.graph);
    stats.refine_pairs = refined.pairs;
    stats.seconds_refining = Seconds(t);
  }

  result.poses.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int node = node_of[k];
    if (node < 0) continue;
    result.poses[k] =
        graph.vertices.at(node) * (local[static_cast<std::size_t>(node)].Inverse() * local[k]);
  }
  stats.submaps = submaps.size();
  stats.mean_match_score = scored ? score_sum / scored : 0.0;
  stats.seconds_total = Seconds(t_start);
  return result;
}

}  // namespace headway::laser
