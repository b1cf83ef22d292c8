#include "pair_refinement.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <thread>

#include "graph_options.hpp"
#include "headway/backend/optimize.hpp"
#include "motion_fusion.hpp"

namespace headway::laser::internal {
namespace {

// A scan's points bucketed in square cells of `cell` metres over their bounding box (compressed
// rows), for neighbour queries within one cell's distance. Built for one node at a time: a 40 m
// scan at 0.3 m cells takes some 70 kB.
class PointIndex {
 public:
  PointIndex(const std::vector<Eigen::Vector2d>& points, double cell)
      : points_(points), inverse_(1.0 / cell) {
    if (points.empty()) return;
    Eigen::Vector2d lo = points.front(), hi = points.front();
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    origin_ = lo;
    width_ = static_cast<int>((hi.x() - lo.x()) * inverse_) + 1;
    height_ = static_cast<int>((hi.y() - lo.y()) * inverse_) + 1;
    start_.assign(static_cast<std::size_t>(width_) * height_ + 1, 0);
    std::vector<int> cell_of(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2i c = CellOf(points[i]);
      cell_of[i] = c.y() * width_ + c.x();
      ++start_[static_cast<std::size_t>(cell_of[i]) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      order_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
          static_cast<int>(i);
    }
    sorted_.reserve(points.size());
    for (const int i : order_) sorted_.push_back(points[static_cast<std::size_t>(i)]);
  }

  // Calls f(index) for every point in the 3 x 3 cells around q.
  template <typename F>
  void ForNear(const Eigen::Vector2d& q, F&& f) const {
    const Eigen::Vector2i c = CellOf(q);
    for (int y = std::max(0, c.y() - 1); y <= std::min(height_ - 1, c.y() + 1); ++y) {
      for (int x = std::max(0, c.x() - 1); x <= std::min(width_ - 1, c.x() + 1); ++x) {
        const std::size_t cell = static_cast<std::size_t>(y) * width_ + x;
        for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
          f(order_[static_cast<std::size_t>(k)]);
        }
      }
    }
  }

  // The nearest point within `max_distance` (<= the cell size), or -1. The three cells of a row
  // are one run of the cell-ordered copy, read in ForNear's order (the same point on ties).
  int Nearest(const Eigen::Vector2d& q, double max_distance) const {
    const Eigen::Vector2i c = CellOf(q);
    const int x0 = std::max(0, c.x() - 1), x1 = std::min(width_ - 1, c.x() + 1);
    int best = -1;
    double best_d2 = max_distance * max_distance;
    for (int y = std::max(0, c.y() - 1); x0 <= x1 && y <= std::min(height_ - 1, c.y() + 1); ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * width_;
      const int end = start_[row + static_cast<std::size_t>(x1) + 1];
      for (int k = start_[row + static_cast<std::size_t>(x0)]; k < end; ++k) {
        const double d2 = (sorted_[static_cast<std::size_t>(k)] - q).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = k;
        }
      }
    }
    return best < 0 ? -1 : order_[static_cast<std::size_t>(best)];
  }

 private:
  // Cells outside the box come out beyond [0, width) x [0, height) and match nothing.
  Eigen::Vector2i CellOf(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = (p - origin_) * inverse_;
    auto clamp = [](double v) { return static_cast<int>(std::floor(std::clamp(v, -4.0, 1e8))); };
    return {clamp(d.x()), clamp(d.y())};
  }
  const std::vector<Eigen::Vector2d>& points_;
  double inverse_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0;
  std::vector<int> start_{0};
  std::vector<int> order_;
  std::vector<Eigen::Vector2d> sorted_;  // points_ in order_: a cell's points side by side
};

// A node's points (referenced, not copied) and their unit normals: across the line fitted to the
// point and its `neighbours` nearest (with itself) within `normal_radius`; zero where there are
// fewer than three, or where they lie farther than `max_rms` from their line (0: no limit).
// With grow_rms > 0 the neighbourhood then doubles (2, 4, 8 ... times `neighbours`, all within
// normal_radius) while its points stay within grow_rms (RMS) of their line, and the widest such
// fit gives the normal: a long wall gets a normal from many points, whose range noise averages
// out, a short surface keeps its few.
struct Target {
  Target(const std::vector<Eigen::Vector2d>& p, double normal_radius, std::size_t neighbours,
         double max_rms, double grow_rms = 0.0)
      : points(p) {
    normals.assign(p.size(), Eigen::Vector2d::Zero());
    const double r2 = normal_radius * normal_radius;
    const PointIndex wide(p, normal_radius);
    std::vector<std::pair<double, int>> near;
    // The line through the k nearest: its unit normal and the points' smallest scatter (the sum
    // of their squared distances from it).
    auto fit = [&](std::size_t k, Eigen::Vector2d* normal) {
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (std::size_t m = 0; m < k; ++m) mean += p[static_cast<std::size_t>(near[m].second)];
      mean /= static_cast<double>(k);
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (std::size_t m = 0; m < k; ++m) {
        const Eigen::Vector2d d = p[static_cast<std::size_t>(near[m].second)] - mean;
        cov += d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
      *normal = eig.eigenvectors().col(0);  // smallest eigenvalue: across the line
      return eig.eigenvalues()(0);
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
      near.clear();
      wide.ForNear(p[i], [&](int j) {
        const double d2 = (p[static_cast<std::size_t>(j)] - p[i]).squaredNorm();
        if (d2 <= r2) near.push_back({d2, j});
      });
      if (near.size() < 3) continue;
      const std::size_t k = std::min(neighbours, near.size());
      const std::size_t sorted = grow_rms > 0.0 ? near.size() : k;
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(sorted),
                        near.end());
      Eigen::Vector2d normal;
      // Points farther from their line than max_rms (RMS) lie on a corner or clutter.
      const double scatter = fit(k, &normal);
      if (max_rms > 0.0 && scatter > max_rms * max_rms * static_cast<double>(k)) continue;
      if (grow_rms > 0.0) {
        for (std::size_t wider = 2 * k, last = k; last < near.size(); wider *= 2) {
          const std::size_t n = std::min(wider, near.size());
          Eigen::Vector2d grown;
          if (fit(n, &grown) > grow_rms * grow_rms * static_cast<double>(n)) break;
          normal = grown;
          last = n;
        }
      }
      normals[i] = normal;
    }
    FindView();
  }
  // Whether a point (in this scan's frame) lies inside the wedge of bearings the scan's returns
  // span, widened by one beam's spacing either side: a point outside it could not have been seen.
  bool InView(const Eigen::Vector2d& q) const {
    if (all_round) return true;
    auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return a.x() * b.y() - a.y() * b.x();
    };
    if (span <= M_PI) return cross(view_lo, q) >= 0.0 && cross(q, view_hi) >= 0.0;
    return !(cross(view_hi, q) > 0.0 && cross(q, view_lo) > 0.0);  // not inside the unseen gap
  }
  const std::vector<Eigen::Vector2d>& points;
  std::vector<Eigen::Vector2d> normals;

 private:
  // The visible wedge: the complement of the widest gap between the returns' bearings.
  void FindView() {
    if (points.size() < 3) return;
    std::vector<double> b;
    b.reserve(points.size());
    for (const Eigen::Vector2d& q : points) b.push_back(std::atan2(q.y(), q.x()));
    std::sort(b.begin(), b.end());
    std::vector<double> gaps(b.size());
    std::size_t widest = b.size() - 1;  // the gap from the last bearing round to the first
    gaps[widest] = b.front() + 2.0 * M_PI - b.back();
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
      gaps[i] = b[i + 1] - b[i];
      if (gaps[i] > gaps[widest]) widest = i;
    }
    std::vector<double> sorted_gaps = gaps;
    std::nth_element(sorted_gaps.begin(), sorted_gaps.begin() + sorted_gaps.size() / 2,
                     sorted_gaps.end());
    const double beam = sorted_gaps[sorted_gaps.size() / 2];
    const double unseen = gaps[widest] - 2.0 * beam;
    if (unseen <= 0.0) return;  // returns all round
    const double lo = b[(widest + 1) % b.size()] - beam;
    const double hi = b[widest] + beam;
    view_lo = Eigen::Vector2d(std::cos(lo), std::sin(lo));
    view_hi = Eigen::Vector2d(std::cos(hi), std::sin(hi));
    span = 2.0 * M_PI - unseen;
    all_round = false;
  }
  bool all_round = true;
  double span = 2.0 * M_PI;
  Eigen::Vector2d view_lo = Eigen::Vector2d::UnitX(), view_hi = Eigen::Vector2d::UnitX();
};

struct Icp {
  bool ok = false;
  core::Pose2 pose;                                   // of the source in the target's frame
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();  // weighted J^T J, (x, y, theta)
  int used = 0;
  double overlap = 0.0, rms = 0.0;
};

// `kept` (a pair's information after Truncate) less what it says along the translation that
// `full`'s translation block pins by less than `floor` (1/m^2), if any. That block (the normals'
// n n^T with the heading held) is blind along a featureless corridor's axis itself; the
// generalised eigenvector Truncate drops is tilted from it by a few degrees where a niche's
// returns couple the translation with the heading, and the information kept across the
// corridor then reached along it.
Eigen::Matrix3d WithoutBlindTranslation(const Eigen::Matrix3d& full, const Eigen::Matrix3d& kept,
                                        double floor) {
  const Eigen::Matrix2d t = full.topLeftCorner<2, 2>();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (t + t.transpose()));
  if (eig.eigenvalues()(0) >= floor) return kept;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  u.head<2>() = eig.eigenvectors().col(0);
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u * u.transpose();
  const Eigen::Matrix3d out = P * kept * P;
  return 0.5 * (out + out.transpose());
}

// Point-to-line ICP (Gauss-Newton, residuals beyond 1.5 sigma down-weighted as Huber does).
// With min_eigenvalue > 0 a step moves the pose only along the eigenvectors of the weighted
// J^T J (x, y and theta as they are: a metre against a radian, a return 1 m away) whose
// eigenvalue reaches it, and keeps the initial pose along the rest (Zhang, Kaess & Singh's
// solution remapping; PairRefineOptions::step_evidence_returns).
Icp PointToLine(const Target& target, const PointIndex& index,
                const std::vector<Eigen::Vector2d>& source, const core::Pose2& initial,
                const PairRefineOptions& o, double min_eigenvalue) {
  const double max_range2 = o.max_range * o.max_range;
  constexpr int kIterations = 15;
  constexpr int kMinPoints = 30;
  Icp out;
  double x = initial.x(), y = initial.y(), th = initial.theta();
  const double huber = 1.5 * o.sigma;
  for (int it = 0; it < kIterations; ++it) {
    const double c = std::cos(th), s = std::sin(th);
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    int used = 0;
    double sq = 0.0;
    for (const Eigen::Vector2d& p : source) {
      const Eigen::Vector2d q(c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y);
      // A return the target scan could not have seen (outside its returns' bearings, or beyond
      // the range matched) has no counterpart there; its nearest return is the edge of what
      // the target saw (refine.visible_only).
      if (o.visible_only && (q.squaredNorm() > max_range2 || !target.InView(q))) continue;
      const int k = index.Nearest(q, o.match_distance);
      if (k < 0) continue;
      const Eigen::Vector2d& n = target.normals[static_cast<std::size_t>(k)];
      if (n.x() == 0.0 && n.y() == 0.0) continue;
      const double r = n.dot(q - target.points[static_cast<std::size_t>(k)]);
      const Eigen::Vector3d J(
          n.x(), n.y(), n.dot(Eigen::Vector2d(-s * p.x() - c * p.y(), c * p.x() - s * p.y())));
      const double w = 1.0 / std::max(1.0, std::abs(r) / huber);
      H += w * J * J.transpose();
      g += w * r * J;
      sq += r * r;
      ++used;
    }
    if (used < kMinPoints) return out;
    out.hessian = H;
    out.used = used;
    out.overlap = static_cast<double>(used) / static_cast<double>(source.size());
    out.rms = std::sqrt(sq / used);
    Eigen::Vector3d dx = Eigen::Vector3d::Zero();
    if (min_eigenvalue > 0.0) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(H);
      for (int i = 0; i < 3; ++i) {
        const double lambda = eig.eigenvalues()(i);
        if (lambda < min_eigenvalue) continue;
        const Eigen::Vector3d v = eig.eigenvectors().col(i);
        dx -= v * (v.dot(g) / lambda);
      }
    } else {
      dx = -(H + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(g);
    }
    x += dx.x();
    y += dx.y();
    th += dx.z();
    if (dx.cwiseAbs().maxCoeff() < 1e-5) break;
  }
  out.pose = core::Pose2(x, y, th);
  out.ok = true;
  return out;
}

}  // namespace

PairRefineResult RefineByScanPairs(const core::PoseGraph2& graph,
                                   const std::vector<std::vector<Eigen::Vector2d>>& points,
                                   const std::vector<core::Pose2>* odometry,
                                   const std::vector<Eigen::Matrix3d>* match_information,
                                   const MotionModelOptions& motion, const PairRefineOptions& o,
                                   int threads) {
  PairRefineResult result;
  std::vector<int> ids;
  for (const auto& [id, pose] : graph.vertices) ids.push_back(id);
  const std::size_t n = ids.size();
  // The input's edges between consecutive vertices: kept beside the successor's ICP edge
  // (keep_odometry), and always where that ICP fails, so that the graph stays connected.
  std::map<int, int> successor_of;
  for (std::size_t a = 0; a + 1 < n; ++a) successor_of[ids[a]] = ids[a + 1];
  std::map<int, core::Edge2> chain;
  for (const core::Edge2& e : graph.edges) {
    const auto it = successor_of.find(e.from);
    if (it != successor_of.end() && it->second == e.to) chain.emplace(e.from, e);
  }
  std::vector<Target> targets;
  targets.reserve(n);
  for (int id : ids) {
    targets.emplace_back(points.at(static_cast<std::size_t>(id)), o.normal_radius,
                         static_cast<std::size_t>(o.normal_neighbours), o.max_normal_rms,
                         o.normal_grow_rms);
  }
  const bool calibrate = o.calibrate_odometry && odometry != nullptr;

  const Eigen::Matrix3d evidence_floor =
      Eigen::Matrix3d::Identity() * (o.min_evidence_returns / (o.sigma * o.sigma));
  core::PoseGraph2 current = graph;
  const backend::OptimizeOptions opt = GraphOptions(o.loss_scale);
  for (int round = 0; round < o.rounds; ++round) {
    std::vector<core::Pose2> pose(n);
    for (std::size_t a = 0; a < n; ++a) pose[a] = current.vertices.at(ids[a]);
    // Nodes by x, to find those within the radius without comparing all pairs.
    std::vector<std::size_t> by_x(n);
    for (std::size_t a = 0; a < n; ++a) by_x[a] = a;
    std::sort(by_x.begin(), by_x.end(), [&](std::size_t l, std::size_t r) {
      return pose[l].x() < pose[r].x() || (pose[l].x() == pose[r].x() && l < r);
    });
    std::vector<double> xs(n);
    for (std::size_t k = 0; k < n; ++k) xs[k] = pose[by_x[k]].x();

    std::vector<std::vector<core::Edge2>> found(n);
    std::atomic<std::size_t> next{0};
    auto work = [&]() {
      std::vector<std::pair<double, std::size_t>> near;
      for (std::size_t a; (a = next++) < n;) {
        near.clear();
        const PointIndex index(targets[a].points, o.match_distance);
        const auto lo = std::lower_bound(xs.begin(), xs.end(), pose[a].x() - o.radius);
        for (auto it = lo; it != xs.end() && *it <= pose[a].x() + o.radius; ++it) {
          const std::size_t b = by_x[static_cast<std::size_t>(it - xs.begin())];
          if (b <= a + 1) continue;
          const double d = (pose[b].translation() - pose[a].translation()).norm();
          if (d <= o.radius) near.push_back({d, b});
        }
        std::sort(near.begin(), near.end());
        if (near.size() > static_cast<std::size_t>(o.max_pairs)) near.resize(o.max_pairs);
        if (a + 1 < n) near.insert(near.begin(), {0.0, a + 1});
        for (const auto& [d, b] : near) {
          const core::Pose2 guess = pose[a].Inverse() * pose[b];
          // A full scan counts as at most effective_points independent returns.
          const double share =
              std::min(1.0, o.effective_points / static_cast<double>(targets[b].points.size()));
          const Icp icp = PointToLine(targets[a], index, targets[b].points, guess, o,
                                      o.step_evidence_returns / share);
          if (!icp.ok || icp.overlap < o.min_overlap || icp.rms > o.max_rms) continue;
          const core::Pose2 moved = guess.Inverse() * icp.pose;
          if (moved.translation().norm() > o.max_correction_xy ||
              std::abs(moved.theta()) > o.max_correction_theta) {
            continue;
          }
          Eigen::Matrix3d info = icp.hessian / (o.sigma * o.sigma) * share;
          info = 0.5 * (info + info.transpose()).eval();
          if (o.min_evidence_returns > 0.0) {
            // Along a direction the pair pins less well than one independent return would
            // (sigma across a wall; for the heading, a return 1 m away), ICP slid to wherever
            // the two scans' sparse returns line up, which along a corridor is where the scans
            // were taken from the same place: no evidence, and biased toward standing still.
            bool dropped = false;
            info = WithoutBlindTranslation(info, Truncate(info, evidence_floor, dropped),
                                           evidence_floor(0, 0));
          }
          // ICP's information is about the source pose's parameters in the target's frame; the
          // pose graph's residual is in the frame of the measured pose itself (T_ij^-1 T_i^-1 T_j):
          // turned by the pair's relative heading, so that a pair seen at a right angle does not
          // lend its across-corridor certainty to the other's along-corridor direction.
          found[a].push_back({ids[a], ids[b], icp.pose, InFrameOf(icp.pose, info)});
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();

    std::vector<core::Edge2> odometry_edges;
    core::PoseGraph2 next_graph;
    next_graph.vertices = current.vertices;
    next_graph.fixed = graph.fixed;
    result.pairs = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const bool successor = !found[a].empty() && a + 1 < n && found[a].front().to == ids[a + 1];
      const auto it = chain.find(ids[a]);
      if (calibrate && a + 1 < n) {
        // The odometry's motion through the calibration, beside the front end's edge with only
        // what its scan matches know (their information in the chain edge is the rest).
        const core::Pose2 step = (*odometry)[static_cast<std::size_t>(ids[a])].Inverse() *
                                 (*odometry)[static_cast<std::size_t>(ids[a + 1])];
        odometry_edges.push_back(
            {ids[a], ids[a + 1], step, StepCovariance(step, motion).inverse()});
        if (it != chain.end()) {
          core::Edge2 e = it->second;
          if (match_information) {
            e.information = (*match_information)[static_cast<std::size_t>(ids[a + 1])];
          }
          next_graph.edges.push_back(e);
        }
      } else if (it != chain.end() && (!successor || o.keep_odometry)) {
        next_graph.edges.push_back(it->second);
      }
      result.pairs += found[a].size();
      next_graph.edges.insert(next_graph.edges.end(), found[a].begin(), found[a].end());
    }
    if (!calibrate) {
      current = backend::OptimizePoseGraph(next_graph, opt).graph;
      continue;
    }
    backend::CalibrationPrior prior;  // the motion model's own uncertainty per metre
    prior.mean = {result.odometry_scale, result.odometry_heading_per_metre};
    prior.scale_sigma = motion.translation_per_metre;
    prior.heading_per_metre_sigma = motion.rotation_per_metre;
    auto solved = backend::OptimizeWithOdometryCalibration(next_graph, odometry_edges, prior, opt);
    if (o.estimate_odometry_noise && !odometry_edges.empty()) {
      // The motion model's covariance against what the calibrated odometry does here: the mean
      // whitened residual per degree of freedom at the optimum (one step of Helmert's variance
      // component estimation). Only ever tightened, by at most kMaxTightening in information.
      constexpr double kMaxTightening = 100.0;  // 10x in standard deviation
      double sum = 0.0;
      for (const core::Edge2& e : odometry_edges) {
        sum += SquaredWhitenedResidual(solved.calibration.Corrected(e.T_from_to),
                                       solved.graph.vertices.at(e.from),
                                       solved.graph.vertices.at(e.to), e.information);
      }
      const double per_dof = sum / (3.0 * static_cast<double>(odometry_edges.size()));
      const double tightening =
          per_dof > 0.0 ? std::clamp(1.0 / per_dof, 1.0, kMaxTightening) : kMaxTightening;
      result.odometry_noise_share = 1.0 / std::sqrt(tightening);
      if (tightening > 1.0) {
        for (core::Edge2& e : odometry_edges) e.information *= tightening;
        core::PoseGraph2 again = next_graph;
        again.vertices = solved.graph.vertices;
        prior.mean = solved.calibration;  // the same weak prior, about the first estimate
        solved = backend::OptimizeWithOdometryCalibration(again, odometry_edges, prior, opt);
      }
    }
    const backend::OdometryCalibration& c = solved.calibration;
    result.odometry_scale = c.scale;
    result.odometry_heading_per_metre = c.heading_per_metre;
    result.calibrated = true;
    // The graph handed on (laser_graph.g2o) holds the odometry edges as calibrated
    // measurements: one connected graph, without the calibration as a parameter.
    current = std::move(solved.graph);
    for (core::Edge2 e : odometry_edges) {
      e.T_from_to = c.Corrected(e.T_from_to);
      current.edges.push_back(e);
    }
  }
  result.graph = std::move(current);
  return result;
}

}  // namespace headway::laser::internal
