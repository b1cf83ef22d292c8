#include "headway/render/map_images.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace headway::render {
namespace {

// Map point to pixel for an image of `rows` rows whose lower-left corner is `origin`.
struct Frame {
  Eigen::Vector2d origin;
  double pixel;
  int rows;
  cv::Point ToPixel(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / pixel)),
            rows - 1 - static_cast<int>(std::floor((p.y() - origin.y()) / pixel))};
  }
};

cv::Vec3b OccupancyGrey(std::int8_t v, bool light) {
  std::uint8_t g = 205;
  if (v == core::kUnknownOccupancy) {
    g = light ? 235 : 205;
  } else if (v >= 65) {
    g = light ? 120 : 0;
  } else if (v <= 19) {
    g = 254;
  }
  return {g, g, g};
}

}  // namespace

cv::Mat RenderOccupancy(const core::OccupancyGrid& grid) {
  cv::Mat image(grid.height(), grid.width(), CV_8UC3);
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      image.at<cv::Vec3b>(grid.height() - 1 - iy, ix) = OccupancyGrey(grid.at(ix, iy), false);
    }
  }
  return image;
}

cv::Mat RenderCloudTopView(const pointcloud::ColorCloud& cloud, const core::OccupancyGrid* grid,
                           const TopViewOptions& o) {
  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (p.z < o.z_min || p.z > o.z_max || !std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    order.push_back(i);
    lo = lo.cwiseMin(Eigen::Vector2d(p.x, p.y));
    hi = hi.cwiseMax(Eigen::Vector2d(p.x, p.y));
  }
  if (grid) {
    lo = lo.cwiseMin(grid->origin());
    hi = hi.cwiseMax(grid->origin() +
                     grid->resolution() * Eigen::Vector2d(grid->width(), grid->height()));
  }
  if (!(hi.x() > lo.x()) || !(hi.y() > lo.y())) {
    return cv::Mat(1, 1, CV_8UC3, cv::Scalar(205, 205, 205));
  }
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double pixel = std::max(o.pixel, extent / std::max(16, o.max_size));
  const int cols = static_cast<int>(std::ceil((hi.x() - lo.x()) / pixel)) + 1;
  const int rows = static_cast<int>(std::ceil((hi.y() - lo.y()) / pixel)) + 1;
  const Frame frame{lo, pixel, rows};
  cv::Mat image(rows, cols, CV_8UC3, cv::Scalar(235, 235, 235));
  if (grid) {
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const Eigen::Vector2d p = lo + pixel * Eigen::Vector2d(c + 0.5, rows - 1 - r + 0.5);
        if (const auto cell = grid->CellOf(p)) {
          image.at<cv::Vec3b>(r, c) = OccupancyGrey(grid->at(cell->x(), cell->y()), true);
        }
      }
    }
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cloud[a].z < cloud[b].z; });
  for (std::size_t i : order) {
    const auto& p = cloud[i];
    const cv::Point px = frame.ToPixel({p.x, p.y});
    if (px.x < 0 || px.y < 0 || px.x >= cols || px.y >= rows) continue;
    image.at<cv::Vec3b>(px) = cv::Vec3b(p.b, p.g, p.r);
  }
  return image;
}

cv::Mat RenderCostmap(const core::CostGrid& costs, const CostImageLayers& layers) {
  const int s = std::max(1, layers.scale);
  cv::Mat image(costs.height() * s, costs.width() * s, CV_8UC3);
  for (int iy = 0; iy < costs.height(); ++iy) {
    for (int ix = 0; ix < costs.width(); ++ix) {
      const std::uint8_t v = costs.at(ix, iy);
      cv::Vec3b colour;
      if (v == 255) {
        colour = {160, 160, 160};
      } else if (v == 254) {
        colour = {0, 0, 0};
      } else if (v == 253) {
        colour = {140, 40, 120};
      } else if (v == 0) {
        colour = {255, 255, 255};
      } else {
        // Yellow (low) to red (high): BGR.
        const double a = v / 252.0;
        colour = {static_cast<std::uint8_t>(120 * (1 - a)),
                  static_cast<std::uint8_t>(230 * (1 - a) + 40), 255};
      }
      const int r0 = (costs.height() - 1 - iy) * s, c0 = ix * s;
      image(cv::Rect(c0, r0, s, s)).setTo(cv::Scalar(colour[0], colour[1], colour[2]));
    }
  }
  const Frame frame{costs.origin(), costs.resolution() / s, costs.height() * s};
  auto polyline = [&](const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& colour,
                      int thickness, bool closed) {
    if (pts.size() < 2) return;
    std::vector<cv::Point> px;
    for (const auto& p : pts) px.push_back(frame.ToPixel(p));
    cv::polylines(image, px, closed, colour, thickness, cv::LINE_AA);
  };
  for (const auto& poly : layers.obstacles) polyline(poly, cv::Scalar(200, 0, 200), 2, true);
  for (const auto& f : layers.footprints) {
    const double c = std::cos(f.pose.z()), sn = std::sin(f.pose.z());
    std::vector<Eigen::Vector2d> pts;
    for (const auto& q : f.polygon) {
      pts.emplace_back(f.pose.x() + c * q.x() - sn * q.y(), f.pose.y() + sn * q.x() + c * q.y());
    }
    polyline(pts, cv::Scalar(230, 120, 40), 1, true);
  }
  polyline(layers.global_path, cv::Scalar(0, 0, 230), 2, false);
  polyline(layers.local_path, cv::Scalar(230, 60, 0), 2, false);
  return image;
}

}  // namespace headway::render
