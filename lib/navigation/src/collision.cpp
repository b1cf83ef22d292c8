#include "headway/navigation/collision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "headway/core/pose.hpp"
#include "headway/navigation/costmap.hpp"
#include "headway/navigation/global_planner.hpp"

namespace headway::navigation {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double PointSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(1e-18, ab.squaredNorm()), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

bool SegmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  // Touching or collinear overlap counts as contact.
  return (d1 == 0 && PointSegment(c, a, b) == 0) || (d2 == 0 && PointSegment(d, a, b) == 0) ||
         (d3 == 0 && PointSegment(a, c, d) == 0) || (d4 == 0 && PointSegment(b, c, d) == 0);
}

}  // namespace

bool PointInPolygon(const Polygon& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) +
                    poly[i].x()) {
      in = !in;
    }
  }
  return in;
}

double DistanceToOutline(const Polygon& poly, const Eigen::Vector2d& p) {
  double best = 1e300;
  for (std::size_t i = 0; i < poly.size(); ++i)
    best = std::min(best, PointSegment(p, poly[i], poly[(i + 1) % poly.size()]));
  return best;
}

double PolygonDistance(const Polygon& a, const Polygon& b) {
  if (a.size() < 3 || b.size() < 3) throw std::invalid_argument("a polygon needs 3 vertices");
  double depth = 0.0;
  bool overlap = false;
  for (const auto& p : a) {
    if (PointInPolygon(b, p)) overlap = true, depth = std::max(depth, DistanceToOutline(b, p));
  }
  for (const auto& p : b) {
    if (PointInPolygon(a, p)) overlap = true, depth = std::max(depth, DistanceToOutline(a, p));
  }
  double apart = 1e300;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d &p = a[i], &q = a[(i + 1) % a.size()];
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Eigen::Vector2d &r = b[j], &s = b[(j + 1) % b.size()];
      if (SegmentsCross(p, q, r, s)) overlap = true;
      apart = std::min({apart, PointSegment(p, r, s), PointSegment(q, r, s), PointSegment(r, p, q),
                        PointSegment(s, p, q)});
    }
  }
  if (overlap) return -std::max(depth, 1e-3);
  return apart;
}

Polygon FootprintAt(const Polygon& footprint, const Eigen::Vector3d& pose) {
  const double phi = HeadingOfYaw(pose.z());
  const double s = std::sin(phi), c = std::cos(phi);
  Polygon out;
  out.reserve(footprint.size());
  for (const auto& q : footprint)
    out.emplace_back(pose.x() + s * q.x() + c * q.y(), pose.y() - c * q.x() + s * q.y());
  return out;
}

CollisionChecker::CollisionChecker(const core::CostGrid& costs, Polygon footprint, double cap)
    : costs_(costs), footprint_(std::move(footprint)), cap_(cap), bucket_(1.0) {
  if (footprint_.size() < 3) throw std::invalid_argument("a footprint needs 3 vertices");
  radius_ = 0.0;
  for (const auto& q : footprint_) radius_ = std::max(radius_, q.norm());
  const double r = costs_.resolution();
  buckets_x_ = static_cast<int>(std::ceil(costs_.width() * r / bucket_));
  buckets_y_ = static_cast<int>(std::ceil(costs_.height() * r / bucket_));
  boundary_.resize(static_cast<std::size_t>(buckets_x_) * buckets_y_);
  auto lethal = [&](int x, int y) { return costs_.Contains(x, y) && costs_.at(x, y) == kLethal; };
  for (int y = 0; y < costs_.height(); ++y) {
    for (int x = 0; x < costs_.width(); ++x) {
      if (!lethal(x, y)) continue;
      if (lethal(x - 1, y) && lethal(x + 1, y) && lethal(x, y - 1) && lethal(x, y + 1)) continue;
      const int bx = static_cast<int>(x * r / bucket_), by = static_cast<int>(y * r / bucket_);
      boundary_[static_cast<std::size_t>(by) * buckets_x_ + bx].emplace_back(x, y);
    }
  }
}

double CollisionChecker::Clearance(const Eigen::Vector3d& pose,
                                   const std::vector<Polygon>& obstacles) const {
  const Polygon fp = FootprintAt(footprint_, pose);
  double best = cap_;
  for (const auto& ob : obstacles) {
    if (ob.size() >= 3) best = std::min(best, PolygonDistance(fp, ob));
  }
  // Off the map counts as an obstacle (the machine cannot leave the known grid), and so does a
  // vertex in a lethal cell (a footprint inside solid rock touches no boundary cell).
  const Eigen::Vector2d lo_map = costs_.origin();
  const Eigen::Vector2d hi_map =
      lo_map + costs_.resolution() * Eigen::Vector2d(costs_.width(), costs_.height());
  for (const auto& p : fp) {
    const auto c = costs_.CellOf(p);
    if (!c || costs_.at(c->x(), c->y()) == kLethal) return std::min(best, -1e-3);
    // The map's edge is a wall too: its distance counts (a polygon's nearest point to a
    // rectangle's side is one of its vertices).
    best = std::min(
        {best, p.x() - lo_map.x(), hi_map.x() - p.x(), p.y() - lo_map.y(), hi_map.y() - p.y()});
  }
  // Boundary lethal cells near the footprint, each as its square. A cell whose centre is farther
  // than best + half its diagonal from the footprint cannot lower the minimum.
  const double r = costs_.resolution();
  const Eigen::Vector2d o = costs_.origin();
  const double reach = radius_ + best + r;
  const int bx0 = std::max(0, static_cast<int>((pose.x() - reach - o.x()) / bucket_));
  const int bx1 = std::min(buckets_x_ - 1, static_cast<int>((pose.x() + reach - o.x()) / bucket_));
  const int by0 = std::max(0, static_cast<int>((pose.y() - reach - o.y()) / bucket_));
  const int by1 = std::min(buckets_y_ - 1, static_cast<int>((pose.y() + reach - o.y()) / bucket_));
  const double half_diagonal = r * std::sqrt(0.5);
  for (int by = by0; by <= by1; ++by) {
    for (int bx = bx0; bx <= bx1; ++bx) {
      for (const Eigen::Vector2i& c : boundary_[static_cast<std::size_t>(by) * buckets_x_ + bx]) {
        const Eigen::Vector2d lo(o.x() + c.x() * r, o.y() + c.y() * r);
        const Eigen::Vector2d centre = lo + Eigen::Vector2d(0.5 * r, 0.5 * r);
        if ((centre - pose.head<2>()).norm() > radius_ + best + r) continue;
        const bool inside = PointInPolygon(fp, centre);
        if (!inside && DistanceToOutline(fp, centre) - half_diagonal >= best) continue;
        const Polygon cell{lo, lo + Eigen::Vector2d(r, 0), lo + Eigen::Vector2d(r, r),
                           lo + Eigen::Vector2d(0, r)};
        best = std::min(best, PolygonDistance(fp, cell));
      }
    }
  }
  return best;
}

double CollisionChecker::SweptClearance(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                        const std::vector<Polygon>& obstacles, double step) const {
  const double turn = std::abs(core::NormalizeAngle(to.z() - from.z()));
  const double travel = (to.head<2>() - from.head<2>()).norm() + turn * radius_;
  const int n = std::max(1, static_cast<int>(std::ceil(travel / step)));
  double best = Clearance(from, obstacles);
  for (int k = 1; k <= n; ++k) {
    const double a = static_cast<double>(k) / n;
    const Eigen::Vector3d p(from.x() + a * (to.x() - from.x()), from.y() + a * (to.y() - from.y()),
                            from.z() + a * core::NormalizeAngle(to.z() - from.z()));
    best = std::min(best, Clearance(p, obstacles));
    if (best < 0) break;
  }
  return best;
}

}  // namespace headway::navigation
