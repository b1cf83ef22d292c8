#include "headway/survey/outline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace headway::survey {
namespace {

// Nearest point of segment a-b to p.
Eigen::Vector2d OnSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                          const Eigen::Vector2d& b, double* t) {
  const Eigen::Vector2d d = b - a;
  *t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return a + *t * d;
}

}  // namespace

std::string PartName(OutlinePart part) {
  switch (part) {
    case OutlinePart::kFloor:
      return "floor";
    case OutlinePart::kRightWall:
      return "right wall";
    case OutlinePart::kRoof:
      return "roof";
    case OutlinePart::kLeftWall:
      return "left wall";
  }
  return "?";
}

DesignOutline::DesignOutline(const core::CrossSection& s) : section_(s) {
  if (!(s.width > 0.0 && s.height > 0.0)) {
    throw std::invalid_argument("a design section needs a width and a height > 0");
  }
  hw_ = s.width / 2.0;
  arch_ = s.shape == core::SectionShape::kArch;
  if (arch_) {
    radius_ = std::max(s.arch_radius, hw_);
    centre_z_ = s.height - radius_;
    wall_ = centre_z_ + std::sqrt(radius_ * radius_ - hw_ * hw_);
    if (!(wall_ > 0.0)) throw std::invalid_argument("the arch's springing lies below the floor");
    a0_ = std::atan2(wall_ - centre_z_, hw_);
    a1_ = M_PI - a0_;
    roof_length_ = radius_ * (a1_ - a0_);
    // Rectangle to the springing, plus the circular segment above it.
    const double theta = a1_ - a0_;
    area_ = s.width * wall_ + 0.5 * radius_ * radius_ * (theta - std::sin(theta));
  } else {
    wall_ = s.height;
    roof_length_ = s.width;
    area_ = s.width * s.height;
  }
  length_ = s.width + 2.0 * wall_ + roof_length_;  // floor, walls, roof
}

DesignOutline::Nearest DesignOutline::Locate(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d fl(-hw_, 0.0), fr(hw_, 0.0), wr(hw_, wall_), wl(-hw_, wall_);
  Nearest best;
  double best_d2 = 1e300;
  double t = 0.0;
  auto consider = [&](const Eigen::Vector2d& q, double along, OutlinePart part) {
    const double d2 = (p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best.along = along;
      best.part = part;
    }
  };
  const double w = 2.0 * hw_;
  Eigen::Vector2d q = OnSegment(p, fl, fr, &t);  // t first: arguments have no evaluation order
  consider(q, t * w, OutlinePart::kFloor);
  q = OnSegment(p, fr, wr, &t);
  consider(q, w + t * wall_, OutlinePart::kRightWall);
  if (arch_) {
    // atan2 of a point below the centre lands at the nearer end; a point far below is nearer a
    // wall or the floor anyway.
    const double a = std::clamp(std::atan2(p.y() - centre_z_, p.x()), a0_, a1_);
    q = Eigen::Vector2d(radius_ * std::cos(a), centre_z_ + radius_ * std::sin(a));
    consider(q, w + wall_ + radius_ * (a - a0_), OutlinePart::kRoof);
  } else {
    q = OnSegment(p, wr, wl, &t);
    consider(q, w + wall_ + t * w, OutlinePart::kRoof);
  }
  q = OnSegment(p, wl, fl, &t);
  consider(q, w + wall_ + roof_length_ + t * wall_, OutlinePart::kLeftWall);
  bool inside = p.y() > 0.0 && std::abs(p.x()) < hw_;
  if (inside && p.y() > wall_) {
    inside = arch_ && (p - Eigen::Vector2d(0.0, centre_z_)).norm() < radius_;
  }
  const double d = std::sqrt(best_d2);
  best.distance = inside ? -d : d;
  return best;
}

OutlinePart DesignOutline::PartAt(double along) const {
  const double w = 2.0 * hw_;
  if (along < w) return OutlinePart::kFloor;
  if (along < w + wall_) return OutlinePart::kRightWall;
  if (along < w + wall_ + roof_length_) return OutlinePart::kRoof;
  return OutlinePart::kLeftWall;
}

Eigen::Vector2d DesignOutline::PointAt(double along) const {
  const double w = 2.0 * hw_;
  along = std::clamp(along, 0.0, length_);
  switch (PartAt(along)) {
    case OutlinePart::kFloor:
      return {-hw_ + along, 0.0};
    case OutlinePart::kRightWall:
      return {hw_, along - w};
    case OutlinePart::kRoof: {
      const double u = along - w - wall_;
      if (!arch_) return {hw_ - u, wall_};
      const double a = a0_ + u / radius_;
      return {radius_ * std::cos(a), centre_z_ + radius_ * std::sin(a)};
    }
    case OutlinePart::kLeftWall:
      return {-hw_, wall_ - (along - w - wall_ - roof_length_)};
  }
  return {0.0, 0.0};
}

Eigen::Vector2d DesignOutline::NormalAt(double along) const {
  switch (PartAt(along)) {
    case OutlinePart::kFloor:
      return {0.0, -1.0};
    case OutlinePart::kRightWall:
      return {1.0, 0.0};
    case OutlinePart::kRoof: {
      if (!arch_) return {0.0, 1.0};
      return (PointAt(along) - Eigen::Vector2d(0.0, centre_z_)).normalized();
    }
    case OutlinePart::kLeftWall:
      return {-1.0, 0.0};
  }
  return {0.0, 1.0};
}

double DesignOutline::AngleAt(double along) const {
  const Eigen::Vector2d p = PointAt(along);
  return std::atan2(p.x(), p.y() - section_.height / 2.0) * 180.0 / M_PI;
}

}  // namespace headway::survey
