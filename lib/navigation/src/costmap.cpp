#include "headway/navigation/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "headway/core/options.hpp"

namespace headway::navigation {

std::vector<Eigen::Vector2d> DefaultFootprint() {
  return {{-1.25, -4.5}, {1.25, -4.5}, {1.25, 4.5}, {-1.25, 4.5}};
}

double InscribedRadius(const std::vector<Eigen::Vector2d>& fp) {
  double r = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < fp.size(); ++i) {
    const Eigen::Vector2d a = fp[i], b = fp[(i + 1) % fp.size()];
    const Eigen::Vector2d ab = b - a;
    const double s = std::clamp(-a.dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
    r = std::min(r, (a + s * ab).norm());
  }
  return fp.empty() ? 0.0 : r;
}

double CircumscribedRadius(const std::vector<Eigen::Vector2d>& fp) {
  double r = 0.0;
  for (const auto& p : fp) r = std::max(r, p.norm());
  return r;
}

bool CostmapOptions::IsValid(std::string* why) const {
  const CostmapOptions& o = *this;
  core::OptionChecks need("costmap option ");
  need(o.footprint.size() >= 3, "footprint needs at least 3 vertices");
  need(o.inflation_radius >= 0.0, "inflation_radius must be >= 0");
  need(o.cost_scaling >= 0.0, "cost_scaling must be >= 0");
  need(o.lethal_threshold >= 1 && o.lethal_threshold <= 100,
       "lethal_threshold must be in [1, 100]");
  return need.Passed(why);
}

std::uint8_t InflatedCost(double distance, double inscribed, double k) {
  if (distance <= 0.0) return kLethal;
  if (distance <= inscribed) return kInscribed;
  const double factor = std::exp(-k * (distance - inscribed));
  return static_cast<std::uint8_t>((kInscribed - 1) * factor);
}

core::CostGrid StaticLayer(const core::OccupancyGrid& map, const CostmapOptions& o) {
  core::CostGrid out(map.width(), map.height(), map.resolution(), map.origin(), kFree);
  for (std::size_t i = 0; i < map.data().size(); ++i) {
    const std::int8_t v = map.data()[i];
    if (v == core::kUnknownOccupancy) {
      out.data()[i] = o.track_unknown ? kUnknown : kFree;
    } else if (v >= o.lethal_threshold) {
      out.data()[i] = kLethal;
    }
  }
  return out;
}

std::vector<Eigen::Vector2d> ObstacleOutline(const core::Obstacle& ob, double t) {
  if (t < ob.appear || t >= ob.vanish) return {};
  const Eigen::Vector2d c = ob.position + ob.velocity * (t - ob.appear);
  std::vector<Eigen::Vector2d> out;
  if (!ob.polygon.empty()) {
    for (const auto& p : ob.polygon) out.push_back(c + p);
  } else {
    for (int i = 0; i < 16; ++i) {
      const double a = 2.0 * M_PI * i / 16;
      out.push_back(c + ob.radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  return out;
}

void MarkObstacles(const std::vector<core::Obstacle>& obstacles, double t, core::CostGrid& g) {
  cv::Mat mask(g.height(), g.width(), CV_8UC1, cv::Scalar(0));
  bool any = false;
  for (const auto& ob : obstacles) {
    const auto outline = ObstacleOutline(ob, t);
    if (outline.empty()) continue;
    std::vector<cv::Point> px;
    for (const auto& p : outline) {
      px.emplace_back(static_cast<int>(std::floor((p.x() - g.origin().x()) / g.resolution())),
                      static_cast<int>(std::floor((p.y() - g.origin().y()) / g.resolution())));
    }
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{px}, cv::Scalar(1));
    any = true;
  }
  if (!any) return;
  for (int y = 0; y < g.height(); ++y) {
    const auto* row = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < g.width(); ++x) {
      if (row[x]) g.at(x, y) = kLethal;
    }
  }
}

void Inflate(const CostmapOptions& o, core::CostGrid& g) {
  core::RequireValid(o);
  const double inscribed = InscribedRadius(o.footprint);
  const double res = g.resolution();
  // Exact Euclidean distance (in cells, between cell centres) to the nearest lethal cell.
  cv::Mat not_lethal(g.height(), g.width(), CV_8UC1);
  bool any = false;
  for (int y = 0; y < g.height(); ++y) {
    auto* row = not_lethal.ptr<std::uint8_t>(y);
    for (int x = 0; x < g.width(); ++x) {
      const bool lethal = g.at(x, y) == kLethal;
      row[x] = lethal ? 0 : 255;
      any |= lethal;
    }
  }
  if (!any) return;
  cv::Mat dist;
  cv::distanceTransform(not_lethal, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double cells_radius = std::ceil(o.inflation_radius / res);
  for (int y = 0; y < g.height(); ++y) {
    const float* drow = dist.ptr<float>(y);
    for (int x = 0; x < g.width(); ++x) {
      const double d_cells = drow[x];
      if (d_cells <= 0.0 || d_cells > cells_radius) continue;
      const std::uint8_t cost = InflatedCost(d_cells * res, inscribed, o.cost_scaling);
      std::uint8_t& old = g.at(x, y);
      if (old == kUnknown) {
        if (o.inflate_unknown ? cost > kFree : cost >= kInscribed) old = cost;
      } else {
        old = std::max(old, cost);
      }
    }
  }
}

core::CostGrid BuildCostmap(const core::OccupancyGrid& map,
                            const std::vector<core::Obstacle>& obstacles, double t,
                            const CostmapOptions& o) {
  core::CostGrid g = StaticLayer(map, o);
  MarkObstacles(obstacles, t, g);
  Inflate(o, g);
  return g;
}

}  // namespace headway::navigation
