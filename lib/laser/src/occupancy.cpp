#include "headway/laser/occupancy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "headway/core/options.hpp"
#include "ray_trace.hpp"

namespace headway::laser {
namespace {
double LogOdds(double p) { return std::log(p / (1.0 - p)); }
}  // namespace

bool OccupancyOptions::IsValid(std::string* why) const {
  const OccupancyOptions& o = *this;
  core::OptionChecks need("grid option ");
  need(o.resolution > 0.001 && o.resolution <= 10.0, "resolution must be in (0.001, 10] m");
  need(o.prob_hit > 0.5 && o.prob_hit < 1.0, "prob_hit must be in (0.5, 1)");
  need(o.prob_miss > 0.0 && o.prob_miss < 0.5, "prob_miss must be in (0, 0.5)");
  need(o.clamp_min > 0.0 && o.clamp_min < 0.5 && o.clamp_max > 0.5 && o.clamp_max < 1.0,
       "clamp_min must be in (0, 0.5) and clamp_max in (0.5, 1)");
  need(o.max_range > 0.0, "max_range must be > 0");
  need(o.margin >= 0.0, "margin must be >= 0");
  need(o.no_return_range >= 0.0, "no_return_range must be >= 0");
  need(o.body_radius >= 0.0, "body_radius must be >= 0");
  return need.Passed(why);
}

ScanInMap ProjectScan(const core::LaserScan& scan, const core::Pose3& T, double max_range,
                      double no_return_range) {
  ScanInMap out;
  out.origin = T.translation().head<2>();
  const double reach = std::min(max_range, scan.range_max);
  const double blind = std::min(reach, no_return_range);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.Angle(i);
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    const double r = scan.ranges[i];
    const bool valid = std::isfinite(r) && r >= scan.range_min && r > 0.0;
    if (valid && r < scan.range_max && r <= max_range) {
      out.hits.push_back((T * (r * dir)).head<2>());
    } else if (!valid && r < scan.range_min) {
      continue;  // a reading below the minimum says nothing
    } else if (valid && r < scan.range_max) {
      out.clears.push_back((T * (reach * dir)).head<2>());  // a return beyond max_range
    } else if (blind > 0.0) {
      out.clears.push_back((T * (blind * dir)).head<2>());  // no return
    }
  }
  return out;
}

ScanInMap ProjectScan(const core::LaserScan& scan, const core::Pose2& T, double max_range,
                      double no_return_range) {
  return ProjectScan(scan, T.ToPose3(), max_range, no_return_range);
}

core::OccupancyGrid BuildOccupancyGrid(const std::vector<ScanInMap>& scans,
                                       const OccupancyOptions& o,
                                       const std::vector<Eigen::Vector2d>& body_path) {
  core::RequireValid(o);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& s : scans) {
    grow(s.origin);
    for (const auto& p : s.hits) grow(p);
    for (const auto& p : s.clears) grow(p);
  }
  const double radius = o.body_radius;
  if (radius > 0) {
    for (const auto& p : body_path) {
      grow(p - Eigen::Vector2d::Constant(radius));
      grow(p + Eigen::Vector2d::Constant(radius));
    }
  }
  if (scans.empty() && (radius <= 0 || body_path.empty())) lo = hi = Eigen::Vector2d::Zero();
  const double res = o.resolution;
  const Eigen::Vector2d origin = ((lo.array() - o.margin) / res).floor().matrix() * res;
  const int w = static_cast<int>(std::ceil((hi.x() + o.margin - origin.x()) / res)) + 1;
  const int h = static_cast<int>(std::ceil((hi.y() + o.margin - origin.y()) / res)) + 1;

  const float hit = static_cast<float>(LogOdds(o.prob_hit));
  const float miss = static_cast<float>(LogOdds(o.prob_miss));
  const float lmin = static_cast<float>(LogOdds(o.clamp_min));
  const float lmax = static_cast<float>(LogOdds(o.clamp_max));
  core::Grid2D<float> logodds(w, h, res, origin, 0.0f);
  core::Grid2D<std::uint8_t> known(w, h, res, origin, 0);
  // Per scan: 1 = missed, 2 = hit (a cell is updated once per scan, a hit winning).
  core::Grid2D<std::uint32_t> stamp(w, h, res, origin, 0);
  core::Grid2D<std::uint8_t> kind(w, h, res, origin, 0);
  std::vector<Eigen::Vector2i> touched;
  std::uint32_t scan_id = 0;
  for (const auto& s : scans) {
    ++scan_id;
    touched.clear();
    auto mark = [&](int x, int y, std::uint8_t k) {
      if (!stamp.Contains(x, y)) return;
      if (stamp.at(x, y) != scan_id) {
        stamp.at(x, y) = scan_id;
        kind.at(x, y) = k;
        touched.emplace_back(x, y);
      } else if (k > kind.at(x, y)) {
        kind.at(x, y) = k;
      }
    };
    const Eigen::Vector2i c0 = internal::CellIndex(s.origin, origin, res);
    auto trace = [&](const Eigen::Vector2d& end, bool is_hit) {
      const Eigen::Vector2i c1 = internal::CellIndex(end, origin, res);
      const Eigen::Vector2i cleared =
          is_hit ? internal::CellIndex(internal::ClearEnd(s.origin, end, res), origin, res) : c1;
      internal::TraceCells(c0, cleared, [&](int x, int y) { mark(x, y, 1); });
      if (is_hit) mark(c1.x(), c1.y(), 2);
    };
    for (const auto& p : s.clears) trace(p, false);
    for (const auto& p : s.hits) trace(p, true);
    for (const auto& c : touched) {
      float& l = logodds.at(c.x(), c.y());
      l = std::clamp(l + (kind.at(c.x(), c.y()) == 2 ? hit : miss), lmin, lmax);
      known.at(c.x(), c.y()) = 1;
    }
  }
  core::OccupancyGrid grid(w, h, res, origin, core::kUnknownOccupancy);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!known.at(x, y)) continue;
      const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(logodds.at(x, y))));
      grid.at(x, y) = static_cast<std::int8_t>(std::lround(100.0 * p));
    }
  }
  if (radius > 0) {
    const auto free = static_cast<std::int8_t>(std::lround(100.0 * o.clamp_min));
    const int r = static_cast<int>(std::ceil(radius / res));
    for (const auto& p : body_path) {
      const Eigen::Vector2i c = internal::CellIndex(p, origin, res);
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          const int x = c.x() + dx, y = c.y() + dy;
          if (!grid.Contains(x, y) || grid.at(x, y) != core::kUnknownOccupancy) continue;
          if ((dx * dx + dy * dy) * res * res > radius * radius) continue;
          grid.at(x, y) = free;
        }
      }
    }
  }
  return grid;
}

}  // namespace headway::laser
