#include "headway/navigation/local_planner.hpp"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <tuple>

#include "headway/core/options.hpp"
#include "headway/core/pose.hpp"
#include "headway/navigation/collision.hpp"
#include "headway/navigation/global_planner.hpp"

namespace headway::navigation {
namespace {

constexpr double kFieldCap = 5.0;  // metres

// Outline points of a polygon every `step` metres (its vertices included).
std::vector<Eigen::Vector2d> Outline(const std::vector<Eigen::Vector2d>& polygon, double step) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return out;
}

// Points of the footprint with their depth inside it: the outline every `step` (depth 0) and an
// interior lattice every `interior_step`. An obstacle at distance d from a point of depth delta is
// d - delta from leaving the footprint: negative when it lies inside (a disc the machine would
// drive over is seen, not only one touching the outline).
struct Sample {
  Eigen::Vector2d point;
  double depth;
};
std::vector<Sample> FootprintSamples(const std::vector<Eigen::Vector2d>& fp, double step,
                                     double interior_step) {
  std::vector<Sample> out;
  for (const auto& p : Outline(fp, step)) out.push_back({p, 0.0});
  step = interior_step;
  Eigen::Vector2d lo = fp.front(), hi = fp.front();
  for (const auto& p : fp) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (double y = lo.y() + step; y < hi.y(); y += step) {
    for (double x = lo.x() + step; x < hi.x(); x += step) {
      const Eigen::Vector2d p(x, y);
      if (PointInPolygon(fp, p)) out.push_back({p, DistanceToOutline(fp, p)});
    }
  }
  return out;
}

// Body-frame point (X right, Y forward) at a pose whose motion heading is phi.
template <typename T>
void BodyToMap(const T& x, const T& y, const T& phi, const Eigen::Vector2d& q, T* mx, T* my) {
  const T s = ceres::sin(phi), c = ceres::cos(phi);
  *mx = x + s * q.x() + c * q.y();
  *my = y - c * q.x() + s * q.y();
}

template <typename T>
T Penalty(const T& v, double lo, double hi) {
  if (v > T(hi)) return v - T(hi);
  if (v < T(lo)) return T(lo) - v;
  return T(0.0);
}

template <typename T>
T AngleDiff(const T& a, const T& b) {  // b - a wrapped to (-pi, pi]
  T d = b - a;
  while (d > T(M_PI)) d -= T(2.0 * M_PI);
  while (d <= T(-M_PI)) d += T(2.0 * M_PI);
  return d;
}

struct FieldAdapter {
  enum { DATA_DIMENSION = 1 };
  const core::Grid2D<float>* field;
  void GetValue(int row, int col, double* f) const {
    *f = field->Contains(col, row) ? field->at(col, row) : 0.0;
  }
};

struct ObstacleCost {
  ObstacleCost(const core::Grid2D<float>& field, const std::vector<Sample>& samples, double wanted,
               double weight)
      : adapter{&field},
        interp(adapter),
        field(field),
        samples(samples),
        wanted(wanted),
        weight(weight) {}
  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    const double inv = 1.0 / field.resolution();
    for (std::size_t k = 0; k < samples.size(); ++k) {
      T mx, my;
      BodyToMap(pose[0], pose[1], pose[2], samples[k].point, &mx, &my);
      T d;
      interp.Evaluate((my - field.origin().y()) * inv - 0.5, (mx - field.origin().x()) * inv - 0.5,
                      &d);
      d -= T(samples[k].depth);
      residual[k] = weight * (d < T(wanted) ? T(wanted) - d : T(0.0));
    }
    return true;
  }
  FieldAdapter adapter;
  ceres::BiCubicInterpolator<FieldAdapter> interp;
  const core::Grid2D<float>& field;
  const std::vector<Sample>& samples;
  double wanted, weight;
};

struct ViaCost {
  ViaCost(const Eigen::Vector2d& p, double w) : p(p), w(w) {}
  template <typename T>
  bool operator()(const T* const pose, T* r) const {
    r[0] = w * (pose[0] - p.x());
    r[1] = w * (pose[1] - p.y());
    return true;
  }
  Eigen::Vector2d p;
  double w;
};

struct TimeCost {
  explicit TimeCost(double w) : w(w) {}
  template <typename T>
  bool operator()(const T* const dt, T* r) const {
    r[0] = w * dt[0];
    return true;
  }
  double w;
};

template <typename T>
T SignedSpeed(const T* a, const T* b, const T& dt) {
  const T dx = b[0] - a[0], dy = b[1] - a[1];
  const T dist = ceres::sqrt(dx * dx + dy * dy + T(1e-12));
  const T forward = ceres::cos(a[2]) * dx + ceres::sin(a[2]) * dy;
  return (forward >= T(0.0) ? dist : -dist) / dt;
}

// Velocity limits and kinematics of one segment.
struct SegmentCost {
  SegmentCost(const LocalPlannerOptions& o) : o(o) {}
  template <typename T>
  bool operator()(const T* const a, const T* const b, const T* const dt, T* r) const {
    const T v = SignedSpeed(a, b, dt[0]);
    const T w = AngleDiff(a[2], b[2]) / dt[0];
    r[0] = std::sqrt(o.weight_max_velocity) *
           Penalty(v, -o.max_velocity_backwards * 0.95, o.max_velocity * 0.95);
    r[1] = std::sqrt(o.weight_max_velocity) *
           Penalty(w, -o.max_angular_velocity * 0.95, o.max_angular_velocity * 0.95);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    // Non-holonomic: the segment is tangent to the arc joining the two headings.
    r[2] = std::sqrt(o.weight_kinematics_nh) * ((ceres::cos(a[2]) + ceres::cos(b[2])) * dy -
                                                (ceres::sin(a[2]) + ceres::sin(b[2])) * dx);
    const T forward = ceres::cos(a[2]) * dx + ceres::sin(a[2]) * dy;
    r[3] = std::sqrt(o.weight_kinematics_forward) * (forward < T(0.0) ? -forward : T(0.0));
    return true;
  }
  LocalPlannerOptions o;
};

// Accelerations between two consecutive segments a-b, b-c.
struct AccelerationCost {
  AccelerationCost(const LocalPlannerOptions& o) : o(o) {}
  template <typename T>
  bool operator()(const T* const a, const T* const b, const T* const c, const T* const dt1,
                  const T* const dt2, T* r) const {
    const T v1 = SignedSpeed(a, b, dt1[0]), v2 = SignedSpeed(b, c, dt2[0]);
    const T w1 = AngleDiff(a[2], b[2]) / dt1[0], w2 = AngleDiff(b[2], c[2]) / dt2[0];
    const T h = (dt1[0] + dt2[0]) * T(0.5);
    r[0] = std::sqrt(o.weight_acceleration) *
           Penalty((v2 - v1) / h, -o.max_acceleration * 0.9, o.max_acceleration * 0.9);
    r[1] =
        std::sqrt(o.weight_acceleration) *
        Penalty((w2 - w1) / h, -o.max_angular_acceleration * 0.9, o.max_angular_acceleration * 0.9);
    return true;
  }
  LocalPlannerOptions o;
};

// Acceleration from a known speed (start) or to rest (goal) over one segment.
struct EndAccelerationCost {
  EndAccelerationCost(const LocalPlannerOptions& o, double v, bool at_start)
      : o(o), v(v), at_start(at_start) {}
  template <typename T>
  bool operator()(const T* const a, const T* const b, const T* const dt, T* r) const {
    const T s = SignedSpeed(a, b, dt[0]);
    const T acc = at_start ? (s - T(v)) / dt[0] : (T(v) - s) / dt[0];
    r[0] = std::sqrt(o.weight_acceleration) *
           Penalty(acc, -o.max_acceleration * 0.9, o.max_acceleration * 0.9);
    return true;
  }
  LocalPlannerOptions o;
  double v;
  bool at_start;
};

}  // namespace

bool LocalPlannerOptions::IsValid(std::string* why) const {
  const LocalPlannerOptions& o = *this;
  core::OptionChecks need("local planner option ");
  need(o.max_velocity > 0 && o.max_velocity_backwards >= 0 && o.max_angular_velocity > 0,
       "velocity limits must be > 0");
  need(o.max_acceleration > 0 && o.max_angular_acceleration > 0, "acceleration limits must be > 0");
  need(o.min_clearance >= 0 && o.clearance_margin >= 0, "clearances must be >= 0");
  need(o.horizon > 0 && o.dt_ref > 0 && o.control_period > 0,
       "horizon, dt_ref, control_period > 0");
  need(o.goal_tolerance > 0 && o.iterations >= 1 && o.max_time > 0,
       "goal_tolerance, iterations and max_time must be > 0");
  need(o.stall_time > 0 && o.replan_wait > 0 && o.backup_distance >= 0 && o.agent_standoff >= 0,
       "stall_time, replan_wait > 0, backup_distance and agent_standoff >= 0");
  return need.Passed(why);
}

ClearanceField::ClearanceField(const core::CostGrid& g)
    : field_(g.width(), g.height(), g.resolution(), g.origin(), 0.0f) {
  // Signed: positive outside lethal cells (distance to the nearest one), negative inside
  // (distance to the nearest free cell), so that the band is pushed out of an obstacle that
  // appears on it.
  cv::Mat outside(g.height(), g.width(), CV_8UC1), inside(g.height(), g.width(), CV_8UC1);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const bool lethal = g.at(x, y) == kLethal;
      outside.at<std::uint8_t>(y, x) = lethal ? 0 : 255;
      inside.at<std::uint8_t>(y, x) = lethal ? 255 : 0;
    }
  }
  cv::Mat d_out, d_in;
  cv::distanceTransform(outside, d_out, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(inside, d_in, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const float res = static_cast<float>(g.resolution());
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const float v = g.at(x, y) == kLethal ? -(d_in.at<float>(y, x) - 0.5f) * res
                                            : (d_out.at<float>(y, x) - 0.5f) * res;
      field_.at(x, y) = std::min(v, static_cast<float>(kFieldCap));
    }
  }
}

double ClearanceField::At(double x, double y) const {
  const double fx = (x - field_.origin().x()) / field_.resolution() - 0.5;
  const double fy = (y - field_.origin().y()) / field_.resolution() - 0.5;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const double ax = fx - x0, ay = fy - y0;
  auto v = [&](int cx, int cy) -> double {
    return field_.Contains(cx, cy) ? field_.at(cx, cy) : 0.0;  // off the map: no clearance
  };
  return (1 - ay) * ((1 - ax) * v(x0, y0) + ax * v(x0 + 1, y0)) +
         ay * ((1 - ax) * v(x0, y0 + 1) + ax * v(x0 + 1, y0 + 1));
}

double FootprintClearance(const ClearanceField& field, const std::vector<Eigen::Vector2d>& fp,
                          const Eigen::Vector3d& pose) {
  const double phi = HeadingOfYaw(pose.z());
  double best = kFieldCap;
  for (const auto& q : FootprintSamples(fp, 0.05, 0.25)) {
    double mx, my;
    BodyToMap(pose.x(), pose.y(), phi, q.point, &mx, &my);
    best = std::min(best, field.At(mx, my) - q.depth);
  }
  return best;
}

Band OptimizeBand(const Band& in, const std::vector<Eigen::Vector2d>& via,
                  const ClearanceField& field, const std::vector<Eigen::Vector2d>& footprint,
                  double v0, const LocalPlannerOptions& o) {
  Band band = in;
  const std::size_t n = band.poses.size();
  if (n < 3) return band;
  std::vector<std::array<double, 3>> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = {band.poses[i].x(), band.poses[i].y(), band.poses[i].z()};
  std::vector<double> dt = band.dt;
  const std::vector<Sample> samples = FootprintSamples(footprint, 0.5, 1.0);
  ceres::Problem problem;
  for (std::size_t i = 0; i < n; ++i) problem.AddParameterBlock(x[i].data(), 3);
  problem.SetParameterBlockConstant(x[0].data());
  problem.SetParameterBlockConstant(x[n - 1].data());
  for (std::size_t i = 0; i + 1 < n; ++i) {
    problem.AddParameterBlock(&dt[i], 1);
    problem.SetParameterLowerBound(&dt[i], 0, 0.05);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TimeCost, 1, 1>(
                                 new TimeCost(std::sqrt(o.weight_optimal_time))),
                             nullptr, &dt[i]);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<SegmentCost, 4, 3, 3, 1>(new SegmentCost(o)), nullptr,
        x[i].data(), x[i + 1].data(), &dt[i]);
  }
  for (std::size_t i = 0; i + 2 < n; ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AccelerationCost, 2, 3, 3, 3, 1, 1>(
                                 new AccelerationCost(o)),
                             nullptr, x[i].data(), x[i + 1].data(), x[i + 2].data(), &dt[i],
                             &dt[i + 1]);
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EndAccelerationCost, 1, 3, 3, 1>(
                               new EndAccelerationCost(o, v0, true)),
                           nullptr, x[0].data(), x[1].data(), &dt[0]);
  const double wanted = o.min_clearance + o.clearance_margin;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ObstacleCost, ceres::DYNAMIC, 3>(
            new ObstacleCost(field.grid(), samples, wanted, std::sqrt(o.weight_obstacle)),
            static_cast<int>(samples.size())),
        nullptr, x[i].data());
    if (i < via.size()) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ViaCost, 2, 3>(
                                   new ViaCost(via[i], std::sqrt(o.weight_via_point))),
                               nullptr, x[i].data());
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = o.iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  for (std::size_t i = 0; i < n; ++i) band.poses[i] = {x[i][0], x[i][1], x[i][2]};
  band.dt = dt;
  return band;
}

LocalPlanner::LocalPlanner(std::vector<Eigen::Vector3d> path, std::vector<Eigen::Vector2d> fp,
                           const LocalPlannerOptions& o)
    : path_(std::move(path)), footprint_(std::move(fp)), o_(o) {
  core::RequireValid(o_);
}

void LocalPlanner::SetGlobalPath(std::vector<Eigen::Vector3d> path) {
  path_ = std::move(path);
  progress_ = 0;
  band_ = Band();
}

double LocalPlanner::Limit(double want, double now, double lo, double hi, double acc) const {
  const double T = o_.control_period;
  return std::clamp(std::clamp(want, now - acc * T, now + acc * T), lo, hi);
}

Eigen::Vector3d LocalPlanner::Advance(const Eigen::Vector3d& from, double v, double w) const {
  const double T = o_.control_period;
  const double h = HeadingOfYaw(from.z()) + 0.5 * w * T;
  return Eigen::Vector3d(from.x() + v * T * std::cos(h), from.y() + v * T * std::sin(h),
                         core::NormalizeAngle(from.z() + w * T));
}

std::pair<double, double> LocalPlanner::Toward(double v_want, double w_want, double v,
                                               double w) const {
  return {Limit(v_want, v, -o_.max_velocity_backwards, o_.max_velocity, o_.max_acceleration),
          Limit(w_want, w, -o_.max_angular_velocity, o_.max_angular_velocity,
                o_.max_angular_acceleration)};
}

Band LocalPlanner::InitialBand(const Eigen::Vector3d& pose) {
  const double ds = o_.max_velocity * o_.dt_ref;
  const Eigen::Vector3d goal = path_.back();
  // Progress along the global path (forward search in a window).
  for (std::size_t i = progress_; i < std::min(path_.size(), progress_ + 200); ++i) {
    if ((path_[i].head<2>() - pose.head<2>()).norm() <
        (path_[progress_].head<2>() - pose.head<2>()).norm()) {
      progress_ = i;
    }
  }
  // Polyline ahead: the machine, the previous band's poses still ahead, then the global path.
  const double phi = HeadingOfYaw(pose.z());
  const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
  std::vector<Eigen::Vector2d> line{pose.head<2>()};
  for (const auto& p : band_.poses) {
    if ((p.head<2>() - pose.head<2>()).dot(dir) > 0.2) line.push_back(p.head<2>());
  }
  std::size_t from = progress_ + 1;
  if (line.size() > 1) {
    // Continue with the global path after the previous band's end.
    double best = 1e18;
    for (std::size_t i = progress_; i < path_.size(); ++i) {
      const double d = (path_[i].head<2>() - line.back()).norm();
      if (d < best) best = d, from = i + 1;
      if (d > best + 5.0) break;
    }
  }
  for (std::size_t i = from; i < path_.size(); ++i) line.push_back(path_[i].head<2>());
  // Resample by arc length up to the horizon.
  Band band;
  band.poses.push_back({pose.x(), pose.y(), phi});
  double carried = 0.0, total = 0.0;
  bool ends_at_goal = true;
  for (std::size_t i = 0; i + 1 < line.size() && ends_at_goal; ++i) {
    const Eigen::Vector2d a = line[i], b = line[i + 1];
    const double len = (b - a).norm();
    double s = ds - carried;
    while (s <= len) {
      if (total + ds > o_.horizon) {
        ends_at_goal = false;
        break;
      }
      const Eigen::Vector2d p = a + (b - a) * (s / len);
      band.poses.push_back({p.x(), p.y(), std::atan2(b.y() - a.y(), b.x() - a.x())});
      total += ds;
      s += ds;
    }
    carried = len - (s - ds);
  }
  if (ends_at_goal) {
    if ((band.poses.back().head<2>() - goal.head<2>()).norm() < 0.5 * ds && band.poses.size() > 1) {
      band.poses.pop_back();
    }
    band.poses.push_back({goal.x(), goal.y(), HeadingOfYaw(goal.z())});
  }
  band.dt.assign(band.poses.size() - 1, o_.dt_ref);
  return band;
}

LocalPlanner::Command LocalPlanner::Plan(const Eigen::Vector3d& pose, double v, double w,
                                         const ClearanceField& field) {
  Command cmd;
  if (path_.size() < 2) return cmd;
  Band band = InitialBand(pose);
  std::vector<Eigen::Vector2d> via;
  for (const auto& p : band.poses) via.push_back(p.head<2>());
  const auto t0 = std::chrono::steady_clock::now();
  if (band.poses.size() >= 3) band = OptimizeBand(band, via, field, footprint_, v, o_);
  cmd.band_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  band_ = band;

  // Command: the band's first segment, within the limits.
  double v_cmd = 0.0, w_cmd = 0.0;
  if (band.poses.size() >= 2) {
    const Eigen::Vector3d& a = band.poses[0];
    const Eigen::Vector3d& b = band.poses[1];
    const Eigen::Vector2d d = b.head<2>() - a.head<2>();
    const double dist = d.norm();
    v_cmd =
        (d.dot(Eigen::Vector2d(std::cos(a.z()), std::sin(a.z()))) >= 0 ? dist : -dist) / band.dt[0];
    w_cmd = core::NormalizeAngle(b.z() - a.z()) / band.dt[0];
  }
  double v_new = Limit(v_cmd, v, -o_.max_velocity_backwards, o_.max_velocity, o_.max_acceleration);
  double w_new = Limit(w_cmd, w, -o_.max_angular_velocity, o_.max_angular_velocity,
                       o_.max_angular_acceleration);
  // The command must leave room to stop: from the next pose, braking at the limits, every pose
  // keeps min_clearance; else it is slowed, down to full braking. Below min_clearance already
  // (an obstacle appeared near), any motion that does not come nearer is allowed, so that the
  // machine can back or turn away.
  const double floor =
      std::min(o_.min_clearance, FootprintClearance(field, footprint_, pose) - 1e-6);
  auto safe = [&](double vv, double ww) {
    Eigen::Vector3d p = Advance(pose, vv, ww);
    for (int k = 0; k < 200; ++k) {
      if (FootprintClearance(field, footprint_, p) < floor) return false;
      if (std::abs(vv) < 1e-9 && std::abs(ww) < 1e-9) return true;
      std::tie(vv, ww) = Brake(vv, ww);
      p = Advance(p, vv, ww);
    }
    return true;
  };
  for (int k = 0; k < 6 && !safe(v_new, w_new); ++k) {
    v_new = Limit(0.5 * v_new, v, -o_.max_velocity_backwards, o_.max_velocity, o_.max_acceleration);
    w_new = Limit(0.5 * w_new, w, -o_.max_angular_velocity, o_.max_angular_velocity,
                  o_.max_angular_acceleration);
  }
  if (!safe(v_new, w_new)) std::tie(v_new, w_new) = Brake(v, w);
  cmd.v = v_new;
  cmd.omega = w_new;
  return cmd;
}

}  // namespace headway::navigation
