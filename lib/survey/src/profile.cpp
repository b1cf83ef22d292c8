#include "headway/survey/profile.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

#include "headway/core/options.hpp"
#include "headway/core/parallel.hpp"

namespace headway::survey {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Located {
  double chainage;  // design chainage, metres
  float across, up;
};

// Median of v (non-empty); v is reordered.
double Median(std::vector<double>& v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  double med = v[m];
  if (v.size() % 2 == 0) {
    med = 0.5 * (med + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
  }
  return med;
}

// The median of the outermost layer of at least `min_points` values (values no more than `gap`
// apart), or NaN.
double OuterLayer(std::vector<double> d, double gap, int min_points) {
  std::sort(d.begin(), d.end(), std::greater<double>());
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= d.size(); ++i) {
    if (i < d.size() && d[i - 1] - d[i] <= gap) continue;
    if (static_cast<int>(i - begin) >= min_points) {
      std::vector<double> layer(d.begin() + static_cast<std::ptrdiff_t>(begin),
                                d.begin() + static_cast<std::ptrdiff_t>(i));
      return Median(layer);
    }
    begin = i;
  }
  return kNaN;
}

// Marks as not kept the points (kept ones only) with fewer than `min` neighbours within `radius`
// whose signed distance agrees within `gap` (strays), and those whose neighbourhood runs across
// the outline rather than along it (the face of an object standing on the floor or in front of a
// wall, the underside of a tray): a break's surface follows the design's. `tangent[i]`: the
// outline's direction at point i's nearest outline point.
void DropStraysAndFaces(std::vector<SectionPoint>& pts, const std::vector<Eigen::Vector2d>& tangent,
                        double radius, double gap, int min, double max_angle_deg) {
  auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / radius)); };
  auto key = [](std::int64_t x, std::int64_t y) { return (x << 32) ^ (y & 0xffffffff); };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (pts[i].kept) cells[key(cell(pts[i].across), cell(pts[i].up))].push_back(i);
  }
  const double cos_max = std::cos(max_angle_deg * M_PI / 180.0);
  std::vector<char> drop(pts.size(), 0);
  const double r2 = radius * radius;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].kept) continue;
    int agree = 0, near = 0;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
    const std::int64_t cx = cell(pts[i].across), cy = cell(pts[i].up);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells.find(key(cx + dx, cy + dy));
        if (it == cells.end()) continue;
        for (std::size_t j : it->second) {
          const Eigen::Vector2d e(pts[j].across - pts[i].across, pts[j].up - pts[i].up);
          if (e.squaredNorm() > r2) continue;
          ++near;
          sum += e;
          outer += e * e.transpose();
          if (j != i && std::abs(pts[j].distance - pts[i].distance) <= gap) ++agree;
        }
      }
    }
    if (agree < min) {
      drop[i] = 1;
      continue;
    }
    // The neighbourhood's principal direction, where it is a line (one eigenvalue dominant).
    const Eigen::Vector2d mean = sum / near;
    const Eigen::Matrix2d cov = outer / near - mean * mean.transpose();
    const double tr = cov.trace(), det = cov.determinant();
    const double l1 = 0.5 * tr + std::sqrt(std::max(0.0, 0.25 * tr * tr - det)), l2 = tr - l1;
    if (!(l1 > 4.0 * std::max(l2, 0.0))) continue;
    Eigen::Vector2d dir = std::abs(cov(0, 1)) > 1e-12 ? Eigen::Vector2d(cov(0, 1), l1 - cov(0, 0))
                          : cov(0, 0) >= cov(1, 1)    ? Eigen::Vector2d(1.0, 0.0)
                                                      : Eigen::Vector2d(0.0, 1.0);
    dir.normalize();
    if (std::abs(dir.dot(tangent[i])) < cos_max) drop[i] = 1;
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (drop[i]) pts[i].kept = false;
  }
}

// RoadwayDesign::Locate for many points: a grid of `kCell` cells over the midline's plan, each
// listing the segments within kReach + half a cell's diagonal of its centre, nearest first. A
// point whose nearest candidate lies within kReach has its true nearest among them (any nearer
// segment is within kReach of the point, so listed); others (strays far off the roadway) take the
// full search.
class MidlineLocator {
 public:
  explicit MidlineLocator(const core::RoadwayDesign& design) : design_(design) {
    const auto& m = design.midline();
    lo_ = hi_ = m.front().head<2>();
    for (const auto& p : m) {
      lo_ = lo_.cwiseMin(p.head<2>());
      hi_ = hi_.cwiseMax(p.head<2>());
    }
    lo_ -= Eigen::Vector2d::Constant(kReach + kCell);
    hi_ += Eigen::Vector2d::Constant(kReach + kCell);
    nx_ = static_cast<int>(std::ceil((hi_.x() - lo_.x()) / kCell));
    ny_ = static_cast<int>(std::ceil((hi_.y() - lo_.y()) / kCell));
    cells_.resize(static_cast<std::size_t>(nx_) * ny_);
    // A point of a cell lies within half its diagonal of the centre (1e-9 m for the rounding of
    // which cell it falls in), so a segment is no nearer to it than to the centre less that.
    const double half_diagonal = kCell * std::sqrt(0.5) + 1e-9;
    const double reach = kReach + half_diagonal;
    for (int y = 0; y < ny_; ++y) {
      for (int x = 0; x < nx_; ++x) {
        const Eigen::Vector2d c = lo_ + kCell * Eigen::Vector2d(x + 0.5, y + 0.5);
        auto& list = cells_[static_cast<std::size_t>(y) * nx_ + x];
        for (std::size_t i = 0; i + 1 < m.size(); ++i) {
          const Eigen::Vector2d a = m[i].head<2>(), d = m[i + 1].head<2>() - a;
          const double f = std::clamp((c - a).dot(d) / std::max(1e-12, d.squaredNorm()), 0.0, 1.0);
          const double from_centre = (a + f * d - c).norm();
          if (from_centre <= reach) list.push_back({i, std::max(0.0, from_centre - half_diagonal)});
        }
        // Nearest first, so that a point's search stops at the first segment farther than the
        // nearest it found (a long midline lists some 35 segments a cell, a point needs a few).
        std::sort(list.begin(), list.end(), [](const auto& u, const auto& v) {
          return u.min_distance < v.min_distance ||
                 (u.min_distance == v.min_distance && u.segment < v.segment);
        });
      }
    }
  }

  core::MidlineOffset Locate(const Eigen::Vector3d& p) const {
    const int x = static_cast<int>(std::floor((p.x() - lo_.x()) / kCell));
    const int y = static_cast<int>(std::floor((p.y() - lo_.y()) / kCell));
    if (x >= 0 && y >= 0 && x < nx_ && y < ny_) {
      const auto& list = cells_[static_cast<std::size_t>(y) * nx_ + x];
      if (!list.empty()) {
        const core::MidlineOffset off = design_.LocateNearestFirst(p, list);
        const Eigen::Vector3d q = design_.PointAt(off.chainage);
        if ((p - q).head<2>().norm() <= kReach) return off;
      }
    }
    return design_.Locate(p);
  }

 private:
  static constexpr double kCell = 1.0;   // metres
  static constexpr double kReach = 8.0;  // metres: beyond any roadway's half width and height
  const core::RoadwayDesign& design_;
  Eigen::Vector2d lo_, hi_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<core::RoadwayDesign::Candidate>> cells_;
};

Section MeasureSection(double chainage, std::vector<SectionPoint> pts, const DesignOutline& outline,
                       const ProfileOptions& o) {
  Section s;
  s.chainage = chainage;
  s.design_area = outline.Area();
  s.points = pts.size();
  const int bins = std::max(1, static_cast<int>(std::ceil(outline.Length() / o.bin)));
  const double bin_length = outline.Length() / bins;
  std::vector<std::vector<double>> in_bin(static_cast<std::size_t>(bins));
  std::vector<int> bin_of(pts.size(), 0);
  std::vector<Eigen::Vector2d> tangent(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const DesignOutline::Nearest n = outline.Locate({pts[i].across, pts[i].up});
    const Eigen::Vector2d normal = outline.NormalAt(n.along);
    tangent[i] = Eigen::Vector2d(-normal.y(), normal.x());
    pts[i].distance = static_cast<float>(n.distance);
    pts[i].kept = n.distance <= o.max_overbreak && n.distance >= -o.max_underbreak;
    bin_of[i] = std::clamp(static_cast<int>(n.along / bin_length), 0, bins - 1);
  }
  DropStraysAndFaces(pts, tangent, o.neighbour_radius, o.layer_gap, o.min_neighbours,
                     o.max_face_angle);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].kept) continue;
    in_bin[static_cast<std::size_t>(bin_of[i])].push_back(pts[i].distance);
    ++s.points_kept;
  }
  std::vector<double> surface(static_cast<std::size_t>(bins), kNaN);
  for (int b = 0; b < bins; ++b) {
    surface[static_cast<std::size_t>(b)] =
        OuterLayer(in_bin[static_cast<std::size_t>(b)], o.layer_gap, o.min_bin_points);
  }
  // The running median over fixture_width of observed outline (the outline is closed: it wraps):
  // for each observed bin, the nearest 2 * half + 1 observed bins (itself, then outward, skipping
  // unobserved ones) within twice that span. A fixture whose surroundings are partly hidden (the
  // wall in a cable tray's shadow) is still outvoted by the wall seen beyond the shadow; a bin
  // without that many observed neighbours stays unobserved.
  const int half = std::max(0, static_cast<int>(std::lround(o.fixture_width / bin_length / 2.0)));
  const int need = 2 * half + 1;
  s.bin_distance.assign(static_cast<std::size_t>(bins), kNaN);
  std::vector<double> window;
  auto at = [&](int b) { return surface[static_cast<std::size_t>(((b % bins) + bins) % bins)]; };
  for (int b = 0; b < bins; ++b) {
    if (std::isnan(at(b))) continue;
    window.assign(1, at(b));
    for (int k = 1; k <= 2 * half && static_cast<int>(window.size()) < need; ++k) {
      for (const int c : {b - k, b + k}) {
        if (!std::isnan(at(c)) && static_cast<int>(window.size()) < need) window.push_back(at(c));
      }
    }
    if (static_cast<int>(window.size()) == need) {
      s.bin_distance[static_cast<std::size_t>(b)] = Median(window);
    }
  }
  std::vector<double> by_part[4];
  int observed = 0;
  for (int b = 0; b < bins; ++b) {
    const double d = s.bin_distance[static_cast<std::size_t>(b)];
    if (std::isnan(d)) continue;
    ++observed;
    const double along = (b + 0.5) * bin_length;
    const OutlinePlace place{outline.PartAt(along), outline.AngleAt(along), along};
    by_part[static_cast<int>(place.part)].push_back(d);
    if (d > 0.0) {
      s.overbreak_area += d * bin_length;
      if (d > s.max_overbreak) {
        s.max_overbreak = d;
        s.max_overbreak_at = place;
      }
    } else {
      s.underbreak_area += -d * bin_length;
      if (-d > s.max_underbreak) {
        s.max_underbreak = -d;
        s.max_underbreak_at = place;
      }
    }
  }
  s.coverage = static_cast<double>(observed) / bins;
  s.measured_area = s.design_area + s.overbreak_area - s.underbreak_area;
  auto median_of = [&](OutlinePart p) {
    std::vector<double>& v = by_part[static_cast<int>(p)];
    return v.empty() ? kNaN : Median(v);
  };
  s.centre_offset_across =
      0.5 * (median_of(OutlinePart::kRightWall) - median_of(OutlinePart::kLeftWall));
  s.centre_offset_up = 0.5 * (median_of(OutlinePart::kRoof) - median_of(OutlinePart::kFloor));
  s.samples = std::move(pts);
  return s;
}

}  // namespace

bool ProfileOptions::IsValid(std::string* why) const {
  core::OptionChecks need("profile option ");
  need(every > 0.0, "every must be > 0 m");
  need(slice > 0.0 && slice <= every * 4.0, "slice must be in (0, 4 x every] m");
  need(bin >= 0.01 && bin <= 1.0, "bin must be in [0.01, 1] m");
  need(min_bin_points >= 1, "min_bin_points must be >= 1");
  need(layer_gap > 0.0, "layer_gap must be > 0 m");
  need(fixture_width >= 0.0, "fixture_width must be >= 0 m");
  need(neighbour_radius > 0.0 && min_neighbours >= 0,
       "neighbour_radius must be > 0 m and min_neighbours >= 0");
  need(max_overbreak > 0.0 && max_underbreak > 0.0, "max_overbreak and max_underbreak must be > 0");
  need(to >= from, "to must not be below from");
  need(tolerance > 0.0, "tolerance must be > 0 m");
  return need.Passed(why);
}

ProfileResult ComputeProfiles(const std::vector<Eigen::Vector3f>& points,
                              const core::RoadwayDesign& design, const Eigen::Vector3d& origin,
                              const ProfileOptions& o, std::vector<float>* deviation) {
  core::RequireValid(o);
  const auto t0 = std::chrono::steady_clock::now();
  const DesignOutline outline(design.section());
  ProfileResult result;
  result.origin_chainage = design.Locate(origin).chainage;
  const double c0 = result.origin_chainage;
  const MidlineLocator locator(design);
  // Each point located on its own (on every core), then the finite ones kept in their order.
  std::vector<Located> at(points.size());
  std::vector<char> finite(points.size(), 0);
  if (deviation) deviation->assign(points.size(), std::numeric_limits<float>::quiet_NaN());
  core::ParallelFor(points.size(), 0, 4096, [&](std::size_t i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) return;
    const core::MidlineOffset off = locator.Locate(p.cast<double>());
    at[i] = {off.chainage, static_cast<float>(off.lateral), static_cast<float>(off.vertical)};
    finite[i] = 1;
    if (deviation) {
      (*deviation)[i] = static_cast<float>(outline.Locate({off.lateral, off.vertical}).distance);
    }
  });
  std::size_t kept = 0;  // compacted in place, in the points' order
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (finite[i]) at[kept++] = at[i];
  }
  at.resize(kept);
  std::vector<Located> located = std::move(at);
  std::sort(located.begin(), located.end(),
            [](const Located& a, const Located& b) { return a.chainage < b.chainage; });
  result.summary.points = located.size();
  if (located.empty()) return result;
  // Sections lie on the design, half a slice in from its ends (points past an end project onto
  // it), and where the cloud is, or in [from, to].
  double lo = std::max(located.front().chainage, o.slice / 2.0) - c0;
  double hi = std::min(located.back().chainage, design.Length() - o.slice / 2.0) - c0;
  if (o.to > o.from) {
    lo = std::max(lo, o.from);
    hi = std::min(hi, o.to);
  }
  const auto k_lo = static_cast<long>(std::ceil(lo / o.every - 1e-9));
  const auto k_hi = static_cast<long>(std::floor(hi / o.every + 1e-9));
  // Sections measured on every core, kept in chainage order (those without points dropped).
  const std::size_t count = k_hi >= k_lo ? static_cast<std::size_t>(k_hi - k_lo + 1) : 0;
  std::vector<std::optional<Section>> measured(count);
  core::ParallelFor(count, 0, 1, [&](std::size_t j) {
    const double chainage = static_cast<double>(k_lo + static_cast<long>(j)) * o.every;
    const double c = chainage + c0;
    const auto first = std::lower_bound(located.begin(), located.end(), c - o.slice / 2.0,
                                        [](const Located& a, double v) { return a.chainage < v; });
    std::vector<SectionPoint> pts;
    for (auto it = first; it != located.end() && it->chainage <= c + o.slice / 2.0; ++it) {
      pts.push_back({it->across, it->up, 0.0f, false});
    }
    if (!pts.empty()) measured[j] = MeasureSection(chainage, std::move(pts), outline, o);
  });
  for (auto& s : measured) {
    if (s) result.sections.push_back(std::move(*s));
  }
  ProfileSummary& sum = result.summary;
  sum.sections = result.sections.size();
  for (std::size_t i = 0; i < result.sections.size(); ++i) {
    const Section& s = result.sections[i];
    sum.mean_coverage += s.coverage / static_cast<double>(result.sections.size());
    if (i == 0) continue;
    const Section& p = result.sections[i - 1];
    const double ds = s.chainage - p.chainage;
    if (ds > o.every * 1.5) continue;  // a gap without points: not integrated
    sum.overbreak_volume += 0.5 * (p.overbreak_area + s.overbreak_area) * ds;
    sum.underbreak_volume += 0.5 * (p.underbreak_area + s.underbreak_area) * ds;
    sum.design_volume += 0.5 * (p.design_area + s.design_area) * ds;
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

Eigen::Matrix<std::uint8_t, 3, 1> DeviationColour(double d, double scale, double limit) {
  if (!std::isfinite(d) || std::abs(d) > limit) return {160, 160, 160};
  // Blue (under) - cyan - green (on the design) - yellow - red (over).
  const double t = std::clamp(d / scale, -1.0, 1.0);
  auto u8 = [](double v) { return static_cast<std::uint8_t>(std::lround(255.0 * v)); };
  if (t < 0.0) {
    const double a = -t;
    return {0, u8(a > 0.5 ? 2.0 * (1.0 - a) : 1.0), u8(std::min(1.0, 2.0 * a))};
  }
  return {u8(std::min(1.0, 2.0 * t)), u8(t > 0.5 ? 2.0 * (1.0 - t) : 1.0), 0};
}

}  // namespace headway::survey
