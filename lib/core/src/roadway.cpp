#include "headway/core/roadway.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "headway/core/frames.hpp"

namespace headway::core {

RoadwayDesign::RoadwayDesign(std::vector<Eigen::Vector3d> midline, CrossSection section)
    : midline_(std::move(midline)), section_(section) {
  if (midline_.size() < 2) throw std::invalid_argument("a midline needs at least two points");
  chainage_.push_back(0.0);
  for (std::size_t i = 1; i < midline_.size(); ++i) {
    const double d = (midline_[i] - midline_[i - 1]).norm();
    if (!(d > 1e-9)) throw std::invalid_argument("midline points must be distinct");
    chainage_.push_back(chainage_.back() + d);
  }
}

std::size_t RoadwayDesign::SegmentAt(double s) const {
  const auto it = std::upper_bound(chainage_.begin(), chainage_.end(), s);
  const std::size_t hi = static_cast<std::size_t>(it - chainage_.begin());
  return std::min(std::max<std::size_t>(hi, 1), chainage_.size() - 1) - 1;
}

Eigen::Vector3d RoadwayDesign::PointAt(double s) const {
  s = std::max(0.0, std::min(Length(), s));
  const std::size_t i = SegmentAt(s);
  const double f = (s - chainage_[i]) / (chainage_[i + 1] - chainage_[i]);
  return midline_[i] + f * (midline_[i + 1] - midline_[i]);
}

Eigen::Vector3d RoadwayDesign::TangentAt(double s) const {
  const std::size_t i = SegmentAt(std::max(0.0, std::min(Length(), s)));
  return (midline_[i + 1] - midline_[i]).normalized();
}

MidlineOffset RoadwayDesign::Locate(const Eigen::Vector3d& p) const {
  std::vector<std::size_t> all(Segments());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return LocateAmong(p, all);
}

double RoadwayDesign::SquaredDistanceTo(const Eigen::Vector3d& p, std::size_t i, double* f) const {
  const Eigen::Vector3d a = midline_[i], d = midline_[i + 1] - midline_[i];
  const Eigen::Vector2d d2 = d.head<2>();
  double t = d2.squaredNorm() > 1e-12 ? (p - a).head<2>().dot(d2) / d2.squaredNorm() : 0.0;
  t = std::max(0.0, std::min(1.0, t));
  *f = t;
  const Eigen::Vector3d q = a + t * d;
  return (p - q).head<2>().squaredNorm();
}

MidlineOffset RoadwayDesign::OffsetOn(const Eigen::Vector3d& p, std::size_t i, double f) const {
  MidlineOffset out;
  const Eigen::Vector3d a = midline_[i], d = midline_[i + 1] - midline_[i];
  const Eigen::Vector3d q = a + f * d;
  const Eigen::Vector3d t = d.normalized();
  const Eigen::Vector2d right = Eigen::Vector2d(t.y(), -t.x()).normalized();
  out.chainage = chainage_[i] + f * (chainage_[i + 1] - chainage_[i]);
  out.lateral = (p - q).head<2>().dot(right);
  out.vertical = p.z() - q.z();
  out.heading = std::atan2(-t.x(), t.y());
  out.grade = std::asin(std::max(-1.0, std::min(1.0, t.z())));
  return out;
}

MidlineOffset RoadwayDesign::LocateAmong(const Eigen::Vector3d& p,
                                         const std::vector<std::size_t>& segments) const {
  // Nearest point over the segments (horizontal distance first, so a grade does not bias it);
  // the first of equally near ones. The offsets (a square root, atan2, asin) only for it.
  double best = 1e300;
  std::size_t best_i = 0;
  double best_f = 0.0;
  bool found = false;
  for (const std::size_t i : segments) {
    double f = 0.0;
    const double dist = SquaredDistanceTo(p, i, &f);
    if (dist < best) {
      best = dist;
      best_i = i;
      best_f = f;
      found = true;
    }
  }
  return found ? OffsetOn(p, best_i, best_f) : MidlineOffset{};
}

MidlineOffset RoadwayDesign::LocateNearestFirst(const Eigen::Vector3d& p,
                                                const std::vector<Candidate>& candidates) const {
  double best = 1e300;
  std::size_t best_i = 0;
  double best_f = 0.0;
  bool found = false;
  for (const Candidate& c : candidates) {
    // The margin leaves to the exact comparison any segment whose bound is within rounding of
    // the best (a tie there goes to the lower index, as in LocateAmong).
    if (found && c.min_distance * c.min_distance > best * (1.0 + 1e-9) + 1e-12) break;
    double f = 0.0;
    const double dist = SquaredDistanceTo(p, c.segment, &f);
    if (dist < best || (dist == best && c.segment < best_i)) {
      best = dist;
      best_i = c.segment;
      best_f = f;
      found = true;
    }
  }
  return found ? OffsetOn(p, best_i, best_f) : MidlineOffset{};
}

BodyPoseReport ReportBodyPose(const Pose3& T_map_body, const RoadwayDesign* design) {
  constexpr double kDeg = 180.0 / M_PI;
  const BodyAngles a = BodyAnglesFromRotation(T_map_body.RotationMatrix());
  BodyPoseReport r;
  r.yaw_deg = a.yaw * kDeg;
  r.pitch_deg = a.pitch * kDeg;
  r.roll_deg = a.roll * kDeg;
  r.position = T_map_body.translation();
  if (design != nullptr) {
    r.has_deviation = true;
    r.offset = design->Locate(r.position);
    r.heading_error_deg = NormalizeAngle(a.yaw - r.offset.heading) * kDeg;
  }
  return r;
}

std::string SectionShapeName(SectionShape shape) {
  return shape == SectionShape::kArch ? "arch" : "rectangle";
}

std::optional<SectionShape> ParseSectionShape(const std::string& name) {
  if (name == "rectangle") return SectionShape::kRectangle;
  if (name == "arch") return SectionShape::kArch;
  return std::nullopt;
}

}  // namespace headway::core
