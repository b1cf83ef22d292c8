#include "headway/sim/motion.hpp"

#include <algorithm>
#include <cmath>

#include "headway/core/frames.hpp"

namespace headway::sim {
namespace {

double Deg(double d) { return d * M_PI / 180.0; }

}  // namespace

Midline::Midline(const RoadwayOptions& o)
    : start_(o.behind),
      face_(o.behind + o.drive_length + o.face_margin),
      grade_(std::atan(o.grade_pct / 100.0)),
      curve_begin_(o.behind + o.curve_start),
      curve_end_(o.behind + o.curve_start + o.curve_length),
      curvature_(o.curve_radius != 0.0 ? 1.0 / o.curve_radius : 0.0) {
  // Integrate the plan position on a fine grid; the machine's start is the origin.
  const std::size_t n = static_cast<std::size_t>(std::ceil(face_ / step_)) + 2;
  xy_.assign(n, Eigen::Vector2d::Zero());
  for (std::size_t i = 1; i < n; ++i) {
    const double s_mid = (static_cast<double>(i) - 0.5) * step_;
    const double h = Heading(s_mid);
    xy_[i] = xy_[i - 1] + step_ * Eigen::Vector2d(-std::sin(h), std::cos(h));
  }
  // Shift so that the start chainage lies at the origin.
  const double f = start_ / step_;
  const std::size_t k = static_cast<std::size_t>(f);
  const Eigen::Vector2d origin = xy_[k] + (f - static_cast<double>(k)) * (xy_[k + 1] - xy_[k]);
  for (auto& p : xy_) p -= origin;
}

double Midline::Heading(double s) const {
  const double before = std::min(std::max(s, curve_begin_), curve_end_) - curve_begin_;
  return curvature_ * before;
}

Eigen::Vector3d Midline::Point(double s) const {
  const double f = std::max(0.0, std::min(s / step_, static_cast<double>(xy_.size() - 2)));
  const std::size_t k = static_cast<std::size_t>(f);
  const Eigen::Vector2d p = xy_[k] + (f - static_cast<double>(k)) * (xy_[k + 1] - xy_[k]);
  // Beyond the integrated range (behind chainage 0) continue straight.
  Eigen::Vector2d q = p;
  if (s < 0) q += s * Eigen::Vector2d(-std::sin(Heading(0)), std::cos(Heading(0)));
  return {q.x(), q.y(), (s - start_) * std::tan(grade_)};
}

Eigen::Vector3d Midline::Forward(double s) const {
  const double h = Heading(s);
  return {-std::sin(h), std::cos(h), 0.0};
}

Eigen::Vector3d Midline::Right(double s) const {
  const double h = Heading(s);
  return {std::cos(h), std::sin(h), 0.0};
}

core::RoadwayDesign Midline::Design(const RoadwayOptions& o, double step) const {
  std::vector<Eigen::Vector3d> points;
  for (double s = 0.0; s < face_ - 1e-9; s += step) points.push_back(Point(s));
  points.push_back(Point(face_));
  core::CrossSection section;
  section.shape = core::ParseSectionShape(o.shape).value_or(core::SectionShape::kRectangle);
  section.width = o.width;
  section.height = o.height;
  section.arch_radius = o.arch_radius;
  return core::RoadwayDesign(std::move(points), section);
}

MotionPlan::MotionPlan(const Midline& midline, const MotionOptions& options, double drive_length)
    : midline_(midline), options_(options) {
  const double s_start = midline.start_chainage();
  std::vector<double> stops;
  for (double c : options.cut_stops) {
    if (c > 0 && c <= drive_length + 1e-9) stops.push_back(c);
  }
  std::sort(stops.begin(), stops.end());
  double t = 0.0, s = s_start;
  auto move_to = [&](double target) {
    const double d = std::abs(target - s);
    if (d < 1e-9) return;
    // Trapezoidal speed profile: accelerate over `ramp` seconds.
    const double v = options.speed, ramp = options.ramp;
    const double T = d < v * ramp ? 2.0 * std::sqrt(d * ramp / v) : d / v + ramp;
    phases_.push_back({t, t + T, s, target});
    t += T;
    s = target;
  };
  for (double c : stops) {
    move_to(s_start + c);
    phases_.push_back({t, t + options.cut_duration, s, s});
    t += options.cut_duration;
  }
  move_to(s_start + drive_length);
  move_to(s_start);
  duration_ = t;
}

double MotionPlan::PhaseChainage(const Phase& p, double t) const {
  if (p.s0 == p.s1) return p.s0;
  const double d = std::abs(p.s1 - p.s0), T = p.t1 - p.t0, tau = t - p.t0;
  double travelled;
  const double v = options_.speed, ramp = options_.ramp;
  if (d < v * ramp) {
    // Triangular profile: peak speed at T / 2.
    const double a = 4.0 * d / (T * T);
    travelled = tau < T / 2 ? 0.5 * a * tau * tau : d - 0.5 * a * (T - tau) * (T - tau);
  } else {
    const double a = v / ramp;
    if (tau < ramp) {
      travelled = 0.5 * a * tau * tau;
    } else if (tau > T - ramp) {
      travelled = d - 0.5 * a * (T - tau) * (T - tau);
    } else {
      travelled = 0.5 * v * ramp + v * (tau - ramp);
    }
  }
  return p.s0 + (p.s1 > p.s0 ? travelled : -travelled);
}

double MotionPlan::ChainageAt(double t) const {
  if (phases_.empty()) return midline_.start_chainage();
  t = std::max(0.0, std::min(duration_, t));
  for (const auto& p : phases_) {
    if (t <= p.t1) return PhaseChainage(p, t);
  }
  return phases_.back().s1;
}

core::Pose3 MotionPlan::BodyAt(double t) const {
  t = std::max(0.0, std::min(duration_, t));
  const double s = ChainageAt(t);
  const double u = s - midline_.start_chainage();  // distance from the start
  const double k = 2.0 * M_PI / options_.weave_wavelength;
  // 1 - cos: the weave starts on the midline and parallel to it, so the first body pose is the
  // start pose itself.
  const double lateral = options_.weave_amplitude * (1.0 - std::cos(k * u));
  const double slope = options_.weave_amplitude * k * std::sin(k * u);
  double cut = 0.0;
  for (const auto& p : phases_) {
    if (p.s0 == p.s1 && t >= p.t0 && t <= p.t1) {
      cut = Deg(options_.cut_yaw) * std::sin(2.0 * M_PI * (t - p.t0) / (p.t1 - p.t0));
    }
  }
  core::BodyAngles angles;
  // Weaving to the right (lateral growing with chainage) turns the heading right (yaw < 0).
  const double w = 2.0 * M_PI * options_.oscillation_speedup;  // rad/s at a period of 1 s
  angles.yaw = midline_.Heading(s) - std::atan(slope) + cut +
               Deg(options_.yaw_amplitude) * std::sin(w * t / 9.0);
  angles.pitch = midline_.Grade() + Deg(options_.pitch_amplitude) * std::sin(w * t / 6.5);
  angles.roll = Deg(options_.roll_amplitude) * std::sin(w * t / 11.0);
  const Eigen::Vector3d position = midline_.Point(s) + lateral * midline_.Right(s);
  return core::Pose3(core::RotationFromBodyAngles(angles), position);
}

}  // namespace headway::sim
