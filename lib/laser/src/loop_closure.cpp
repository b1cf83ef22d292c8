#include "loop_closure.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iterator>
#include <thread>
#include <unordered_map>

#include "graph_options.hpp"
#include "motion_fusion.hpp"

namespace headway::laser::internal {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Submap `s`'s local frame in the map frame, through its reference node.
core::Pose2 SubmapToMap(const Submap& s, const LocalTrajectory& front,
                        const core::PoseGraph2& graph) {
  return graph.vertices.at(s.reference) *
         front.local()[static_cast<std::size_t>(s.reference)].Inverse();
}

}  // namespace

LoopCloser::LoopCloser(const SlamOptions& options, int threads, SlamStats* stats)
    : o_(options),
      fuse_(options.front_end.fuse == "true"),
      threads_(threads),
      stats_(stats),
      weights_{1.0, options.translation_weight, options.rotation_weight,
               options.refine_distance_cap},
      cap_(options.refine_distance_cap > 0.0 ? options.refine_distance_cap : 0.3) {}

bool LoopCloser::Consistent(const core::Pose2& a, const core::Pose2& b) const {
  const core::Pose2 d = a.Inverse() * b;
  return d.translation().norm() <= o_.loop_consistency_xy &&
         std::abs(d.theta()) <= o_.loop_consistency_theta;
}

// loop_window_from_loops: three times the median correction per metre of the path their window
// grew with (since the anchor; with loop_window_path the unanchored path) of the loops kept so far
// (a correction over less than 10 m says little of a rate), once five are kept; never below 0.01 m
// a metre nor above loop_linear_per_metre. The median, so that one wrong loop kept does not open
// every later window.
double LoopCloser::WindowRate() const {
  if (!o_.loop_window_from_loops || rates_.size() < 5) return o_.loop_linear_per_metre;
  std::vector<double> r = rates_;
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2), r.end());
  return std::clamp(3.0 * r[r.size() / 2], std::min(0.01, o_.loop_linear_per_metre),
                    o_.loop_linear_per_metre);
}

void LoopCloser::Accept(Pending& p, core::PoseGraph2* graph) {
  if (p.accepted) return;
  p.accepted = true;
  if (!loop_edges_.insert({p.edge.from, p.edge.to}).second) return;
  graph->edges.push_back(p.edge);
  // An anchor only where the loop pins the node in every direction to a third of the smallest
  // window (0.1 m at the defaults); a loop in a featureless corridor (front_end.fuse) keeps the
  // drift prior along it, which pins nothing there.
  const Eigen::Matrix2d info_xy = p.edge.information.topLeftCorner<2, 2>();
  const double weakest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(info_xy).eigenvalues()(0);
  const double sigma = o_.loop_linear_min / 3.0;
  if (weakest * sigma * sigma >= 1.0) {
    anchor_edges_.insert({p.edge.from, p.edge.to});
    anchors_.insert(p.driven);
  }
  rates_.push_back(p.correction.translation().norm() / std::max(p.span, 10.0));  // m per m
  ++stats_->loops;
  ++loops_since_optimization_;
}

double LoopCloser::UnanchoredPath(double driven, double reference_driven) const {
  // The node's side: back to the last kept loop at or before it (the first node, the map's
  // origin, is one). The submap's: to the nearest kept loop on either side of its reference.
  auto before = [&](double x) {
    auto it = anchors_.upper_bound(x);
    return it == anchors_.begin() ? 0.0 : *std::prev(it);
  };
  const auto after = anchors_.lower_bound(reference_driven);
  double submap_side = reference_driven - before(reference_driven);
  if (after != anchors_.end()) submap_side = std::min(submap_side, *after - reference_driven);
  return (driven - before(driven)) + submap_side;
}

bool LoopCloser::Awaiting(const Pending& p) const {
  const std::size_t span =
      static_cast<std::size_t>(std::max(1, o_.loop_every) * std::max(0, o_.loop_confirm_nodes));
  return !p.accepted && stats_->nodes - p.node_count <= span;
}

bool LoopCloser::Distinct(const Pending& a, std::size_t node_count, double driven) const {
  const std::size_t nodes = std::max(a.node_count, node_count) - std::min(a.node_count, node_count);
  return nodes >= static_cast<std::size_t>(std::max(1, o_.loop_every)) ||
         std::abs(a.driven - driven) >= std::max(1, o_.loop_every) * o_.node_translation;
}

bool LoopCloser::CanConfirm(const Pending& p, double driven) const {
  return Awaiting(p) && Distinct(p, stats_->nodes, driven);
}

void LoopCloser::SearchIfDue(int id, const std::vector<Eigen::Vector2d>& points,
                             const std::vector<Eigen::Vector2d>& normals,
                             const LocalTrajectory& front, core::PoseGraph2* graph) {
  const double driven = front.driven()[static_cast<std::size_t>(id)];
  if (stats_->nodes % static_cast<std::size_t>(std::max(1, o_.loop_every)) == 0) {
    Search(id, points, normals, front, graph);
  } else if (std::any_of(pending_.begin(), pending_.end(),
                         [&](const Pending& p) { return CanConfirm(p, driven); })) {
    Search(id, points, normals, front, graph, true);
  }
}

bool LoopCloser::OptimizationDue(bool at_end) const {
  return loops_since_optimization_ > 0 &&
         (at_end || nodes_since_optimization_ >= static_cast<std::size_t>(o_.optimize_every));
}

void LoopCloser::Optimize(const LocalTrajectory& front, core::PoseGraph2* graph) {
  const auto t = std::chrono::steady_clock::now();
  const backend::OptimizeOptions options = GraphOptions(
      o_.loop_loss_scale, o_.loop_loss == "huber" ? backend::Loss::kHuber : backend::Loss::kCauchy);
  for (int round = 0; round < 3; ++round) {
    *graph = backend::OptimizePoseGraph(*graph, options).graph;
    ++stats_->optimizations;
    // Loops that disagree with the optimised graph are dropped.
    const std::size_t before = graph->edges.size();
    auto disagrees = [&](const core::Edge2& e) {
      if (!loop_edges_.count({e.from, e.to})) return false;
      const double r = std::sqrt(SquaredWhitenedResidual(e.T_from_to, graph->vertices.at(e.from),
                                                         graph->vertices.at(e.to), e.information));
      if (r <= o_.loop_reject_sigmas) return false;
      loop_edges_.erase({e.from, e.to});
      if (anchor_edges_.erase({e.from, e.to}) > 0) {
        const auto a = anchors_.find(front.driven()[static_cast<std::size_t>(e.to)]);
        if (a != anchors_.end()) anchors_.erase(a);
      }
      ++stats_->loops_rejected;
      return true;
    };
    graph->edges.erase(std::remove_if(graph->edges.begin(), graph->edges.end(), disagrees),
                       graph->edges.end());
    if (graph->edges.size() == before) break;
  }
  // Each submap's newest kept loop: from there on the graph places nodes relative to the
  // submap as well as the loop did, and only the path driven since adds uncertainty.
  std::unordered_map<int, Submap*> by_reference;
  for (const auto& s : front.submaps()) {
    if (s->finished) by_reference[s->reference] = s.get();
  }
  for (const auto& e : graph->edges) {
    if (!loop_edges_.count({e.from, e.to})) continue;
    const auto it = by_reference.find(e.from);
    if (it == by_reference.end()) continue;
    it->second->anchored_driven =
        std::max(it->second->anchored_driven, front.driven()[static_cast<std::size_t>(e.to)]);
  }
  stats_->seconds_optimizing += SecondsSince(t);
  nodes_since_optimization_ = loops_since_optimization_ = 0;
  pending_.clear();  // corrections were relative to the estimate before this optimisation
}

bool LoopCloser::Verify(const core::Pose2& predicted, const Eigen::Vector2d& window,
                        const Match& found, const Eigen::Matrix3d& match_information,
                        core::Pose2* measured, Eigen::Matrix3d* information) {
  *measured = found.pose;
  *information = Information(o_.loop_sigma_xy, o_.loop_sigma_theta);
  if (!fuse_) return true;
  // The search window is three standard deviations of the drift since the submap was anchored:
  // a prior on where the node lies in the submap. Fused with the match by its information, a
  // loop keeps the prior along what the scan does not constrain (along a corridor's length it
  // says nothing), and is refused when the drift cannot explain it.
  const double sl = window.x() / 3.0, sa = window.y() / 3.0;
  const Eigen::Matrix3d prior = Eigen::Vector3d(sl * sl, sl * sl, sa * sa).asDiagonal();
  // A loop edge is trusted to loop_sigma_*: it keeps only the directions the match pins at least
  // that well (a niche far down a corridor pins its length only loosely).
  const Eigen::Vector3d trusted_variance(o_.loop_sigma_xy * o_.loop_sigma_xy,
                                         o_.loop_sigma_xy * o_.loop_sigma_xy,
                                         o_.loop_sigma_theta * o_.loop_sigma_theta);
  const Eigen::Matrix3d trusted = trusted_variance.asDiagonal();
  const Fusion fused =
      FuseMatch(predicted, prior, found.pose, match_information, o_.front_end.gate, &trusted);
  // Refused by the gate, or pinning nothing well enough to be kept: no loop.
  if (!fused.accepted || !(fused.information.cwiseAbs().maxCoeff() > 0.0)) {
    ++stats_->loops_gated;
    return false;
  }
  // An optimum on the window's edge along a direction the match is trusted in is no verified
  // peak: the score still rose toward the outside (a corridor's ridge, a place that aliases),
  // and where it stopped is the window's doing.
  const Eigen::Vector2d moved = found.pose.translation() - predicted.translation();
  const double edge = window.x() - o_.resolution;
  const Eigen::Matrix3d prior_information = prior.inverse();
  const bool on_edge =
      (std::abs(moved.x()) >= edge && fused.information(0, 0) > prior_information(0, 0)) ||
      (std::abs(moved.y()) >= edge && fused.information(1, 1) > prior_information(1, 1)) ||
      (std::abs(core::NormalizeAngle(found.pose.theta() - predicted.theta())) >=
           0.95 * window.y() &&
       fused.information(2, 2) > prior_information(2, 2));
  if (on_edge) {
    ++stats_->loops_on_edge;
    return false;
  }
  *measured = fused.pose;
  // No surer than loop_sigma_* along what the match constrains.
  *information = WithFloor(InFrameOf(*measured, fused.information), trusted_variance);
  return true;
}

void LoopCloser::Search(int id, const std::vector<Eigen::Vector2d>& points,
                        const std::vector<Eigen::Vector2d>& normals, const LocalTrajectory& front,
                        core::PoseGraph2* graph, bool confirming_only) {
  const auto t_loop = std::chrono::steady_clock::now();
  const std::size_t k = static_cast<std::size_t>(id);
  const std::vector<double>& driven = front.driven();
  // Finished submaps within the radius, at most loop_max_submaps of them, the nearest by centre
  // (ties by age); searched in the order they were built.
  struct Near {
    const Submap* submap;
    core::Pose2 in_submap;  // the node's pose in the submap's local frame
    double distance;        // from the submap's centre, metres
  };
  std::vector<Near> near;
  std::set<int> awaited;  // reference nodes of the submaps with a candidate awaiting confirmation
  if (confirming_only) {
    ++stats_->loop_confirm_searches;
    for (const Pending& p : pending_) {
      if (CanConfirm(p, driven[k])) awaited.insert(p.edge.from);
    }
  }
  for (const auto& s : front.submaps()) {
    if (!s->finished || !s->matcher) continue;
    if (confirming_only && !awaited.count(s->reference)) continue;
    // Not against the submaps the node's own recent trajectory just built.
    if (id - s->nodes.back() < o_.scans_per_submap) continue;
    const core::Pose2 in_submap = SubmapToMap(*s, front, *graph).Inverse() * graph->vertices.at(id);
    const double distance = (in_submap.translation() - s->center).norm();
    if (distance <= o_.loop_search_radius) near.push_back({s.get(), in_submap, distance});
  }
  if (o_.loop_max_submaps > 0 && static_cast<int>(near.size()) > o_.loop_max_submaps) {
    std::stable_sort(near.begin(), near.end(),
                     [](const Near& a, const Near& b) { return a.distance < b.distance; });
    near.resize(static_cast<std::size_t>(o_.loop_max_submaps));
    std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) {
      return a.submap->reference < b.submap->reference;
    });
  }
  // The window (linear, angular) grows with the path driven since the submap was anchored.
  std::vector<Eigen::Vector2d> windows;
  std::vector<double> spans;
  const double rate = WindowRate();
  for (const Near& n : near) {
    const double reference_driven = driven[static_cast<std::size_t>(n.submap->reference)];
    double d = driven[k] - std::max(reference_driven, n.submap->anchored_driven);
    if (o_.loop_window_path) d = std::min(d, UnanchoredPath(driven[k], reference_driven));
    spans.push_back(d);
    windows.emplace_back(
        std::clamp(rate * d, o_.loop_linear_min, o_.loop_linear),
        std::clamp(o_.loop_angular_per_metre * d, o_.loop_angular_min, o_.loop_angular));
    stats_->loop_window_sum += windows.back().x();
  }
  // The score a candidate needs: loop_min_score, or (loop_score_from_front_end) the front end's
  // mean score so far where that is lower: a loop need not match better than the front end's own
  // matches do in this place and with this sensor.
  const double min_score = o_.loop_score_from_front_end && front.mean_match_score() > 0.0
                               ? std::min(o_.loop_min_score, front.mean_match_score())
                               : o_.loop_min_score;
  // Branch and bound on at most loop_points points (every n-th), refinement on all.
  std::vector<Eigen::Vector2d> sparse;
  const std::size_t every =
      std::max<std::size_t>(1, (points.size() + o_.loop_points - 1) / std::max(1, o_.loop_points));
  for (std::size_t i = 0; i < points.size(); i += every) sparse.push_back(points[i]);
  std::vector<Match> found(near.size());
  std::vector<Eigen::Matrix3d> loop_information(near.size(), Eigen::Matrix3d::Zero());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  const int workers = std::min<int>(threads_, static_cast<int>(near.size()));
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&]() {
      for (std::size_t i = next++; i < near.size(); i = next++) {
        const Submap& s = *near[i].submap;
        Match m =
            s.matcher->Search(sparse, near[i].in_submap, windows[i].x(), windows[i].y(), min_score);
        if (m.score > 0.0) {
          const Refined refined = RefineWithCeres(*s.grid, points, m.pose, weights_);
          m.pose = refined.pose;
          if (fuse_)
            loop_information[i] = MatchInformation(points, normals, refined, cap_, o_.front_end);
          m.score = Score(*s.grid, points, m.pose, static_cast<float>(o_.loop_unknown));
          // The node's origin must lie in the submap's observed free space, and the scan
          // overlap what the submap saw.
          const Eigen::Vector2i at = s.grid->CellOf(m.pose.translation());
          const float here = s.grid->AtOr(at.x(), at.y(), 1.0f);
          const double known = KnownFraction(*s.grid, points, m.pose);
          if (here >= 0.5f || known < o_.loop_min_overlap) m.score = 0.0;
        }
        found[i] = m;
      }
    });
  }
  for (auto& t : pool) t.join();
  stats_->loop_searches += near.size();
  // Drop candidates too old to confirm anything.
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const Pending& p) {
                                  return !p.accepted && stats_->nodes > 0 &&
                                         id - p.edge.to >
                                             o_.loop_confirm_nodes * std::max(1, o_.loop_every) * 4;
                                }),
                 pending_.end());
  for (std::size_t i = 0; i < near.size(); ++i) {
    if (found[i].score < min_score) continue;
    ++stats_->loop_candidates;
    const Submap& s = *near[i].submap;
    core::Pose2 measured;
    Eigen::Matrix3d information;
    if (!Verify(near[i].in_submap, windows[i], found[i], loop_information[i], &measured,
                &information)) {
      continue;
    }
    Pending p;
    p.edge = {s.reference, id,
              front.local()[static_cast<std::size_t>(s.reference)].Inverse() * measured,
              information};
    p.correction = near[i].in_submap.Inverse() * measured;
    p.node_count = stats_->nodes;
    p.driven = driven[k];
    p.span = spans[i];
    bool confirmed = false;
    for (Pending& q : pending_) {
      if (Distinct(q, p.node_count, p.driven) && Consistent(q.correction, p.correction)) {
        confirmed = true;
        Accept(q, graph);
      }
    }
    pending_.push_back(p);
    if (confirmed) Accept(pending_.back(), graph);
  }
  stats_->seconds_loops += SecondsSince(t_loop);
}

}  // namespace headway::laser::internal
