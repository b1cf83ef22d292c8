#include "headway/render/profile_images.hpp"

#include <fmt/printf.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

namespace headway::render {
namespace {

const cv::Scalar kInk(40, 40, 40), kGrid(225, 225, 225), kOver(40, 40, 220), kUnder(200, 90, 20);

std::string Text(const char* format, double v) { return fmt::sprintf(format, v); }

}  // namespace

cv::Mat RenderChainagePlot(const survey::ProfileResult& r, double tolerance) {
  const int w = 1000, h = 420, left = 70, right = 20, top = 30, bottom = 70;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  if (r.sections.empty()) return img;
  const double c0 = r.sections.front().chainage,
               c1 = std::max(c0 + 1.0, r.sections.back().chainage);
  double m = 2.0 * tolerance;
  for (const auto& s : r.sections) m = std::max({m, s.max_overbreak, s.max_underbreak});
  m *= 1.15;
  const int plot_h = h - top - bottom;
  auto X = [&](double c) {
    return static_cast<int>(left + (c - c0) / (c1 - c0) * (w - left - right));
  };
  auto Y = [&](double v) { return static_cast<int>(top + (m - v) / (2.0 * m) * plot_h); };
  // Tolerance band and axes.
  cv::rectangle(img, {X(c0), Y(tolerance)}, {X(c1), Y(-tolerance)}, kGrid, cv::FILLED);
  cv::line(img, {X(c0), Y(0)}, {X(c1), Y(0)}, kInk, 1);
  const double step = c1 - c0 > 40 ? 10.0 : c1 - c0 > 10 ? 2.0 : 1.0;
  for (double c = std::ceil(c0 / step) * step; c <= c1 + 1e-9; c += step) {
    cv::line(img, {X(c), top + plot_h}, {X(c), top + plot_h + 5}, kInk, 1);
    cv::putText(img, Text("%.0f", c), {X(c) - 8, top + plot_h + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                kInk, 1, cv::LINE_AA);
  }
  for (double v : {-m / 1.15, -tolerance, tolerance, m / 1.15}) {
    cv::putText(img, Text("%+.2f", v), {5, Y(v) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1,
                cv::LINE_AA);
  }
  // Coverage bars along the bottom.
  for (const auto& s : r.sections) {
    const int x = X(s.chainage);
    const int bar = static_cast<int>(std::lround(18.0 * s.coverage));
    cv::rectangle(img, {x - 2, h - 12 - bar}, {x + 2, h - 12}, cv::Scalar(160, 160, 160),
                  cv::FILLED);
  }
  // The two curves.
  for (std::size_t i = 1; i < r.sections.size(); ++i) {
    const auto& a = r.sections[i - 1];
    const auto& b = r.sections[i];
    cv::line(img, {X(a.chainage), Y(a.max_overbreak)}, {X(b.chainage), Y(b.max_overbreak)}, kOver,
             2, cv::LINE_AA);
    cv::line(img, {X(a.chainage), Y(-a.max_underbreak)}, {X(b.chainage), Y(-b.max_underbreak)},
             kUnder, 2, cv::LINE_AA);
  }
  cv::putText(img,
              "max over-break (m, up), max under-break (m, down), tolerance band; chainage (m)",
              {left, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, kInk, 1, cv::LINE_AA);
  cv::putText(img, "coverage", {5, h - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, kInk, 1, cv::LINE_AA);
  return img;
}

cv::Mat RenderSectionPanels(const survey::ProfileResult& r, const survey::DesignOutline& outline,
                            const std::vector<std::size_t>& which, int columns) {
  const int px = 330;
  columns =
      std::max(1, std::min<int>(columns, static_cast<int>(std::max<std::size_t>(1, which.size()))));
  const int rows = std::max(1, (static_cast<int>(which.size()) + columns - 1) / columns);
  cv::Mat img(rows * px, columns * px, CV_8UC3, cv::Scalar(255, 255, 255));
  const core::CrossSection& cs = outline.section();
  const double margin = 0.7;
  const double scale = (px - 40) / std::max(cs.width + 2 * margin, cs.height + 2 * margin);
  for (std::size_t k = 0; k < which.size(); ++k) {
    if (which[k] >= r.sections.size()) continue;
    const survey::Section& s = r.sections[which[k]];
    const int x0 = static_cast<int>(k % columns) * px, y0 = static_cast<int>(k / columns) * px;
    auto P = [&](const Eigen::Vector2d& p) {
      return cv::Point(static_cast<int>(x0 + px / 2.0 + p.x() * scale),
                       static_cast<int>(y0 + px - 20 - (p.y() + margin) * scale));
    };
    cv::rectangle(img, {x0, y0}, {x0 + px - 1, y0 + px - 1}, kGrid, 1);
    for (const auto& q : s.samples) {
      const auto c = survey::DeviationColour(q.kept ? q.distance : 1e9, 0.3, 1e8);
      const cv::Point p = P({q.across, q.up});
      if (p.x >= x0 && p.y >= y0 && p.x + 1 < x0 + px && p.y + 1 < y0 + px) {
        // A 2 x 2 dot: one pixel a point is too faint to read the colours by.
        cv::rectangle(img, p, p + cv::Point(1, 1), cv::Scalar(c[2], c[1], c[0]), cv::FILLED);
      }
    }
    std::vector<cv::Point> design;
    for (double a = 0.0; a <= outline.Length() + 1e-9; a += 0.05)
      design.push_back(P(outline.PointAt(a)));
    cv::polylines(img, design, true, kInk, 1, cv::LINE_AA);
    const double bin =
        outline.Length() / static_cast<double>(std::max<std::size_t>(1, s.bin_distance.size()));
    for (std::size_t b = 0; b < s.bin_distance.size(); ++b) {
      const double d = s.bin_distance[b];
      if (std::isnan(d)) continue;
      const double a0 = b * bin, a1 = (b + 1) * bin;
      const Eigen::Vector2d n = outline.NormalAt(0.5 * (a0 + a1));
      cv::line(img, P(outline.PointAt(a0) + d * n), P(outline.PointAt(a1) + d * n),
               cv::Scalar(90, 90, 90), 2, cv::LINE_AA);
    }
    const std::string title =
        fmt::sprintf("ch %.2f m  over %.3f  under %.3f  cov %.0f%%", s.chainage, s.max_overbreak,
                     s.max_underbreak, 100.0 * s.coverage);
    cv::putText(img, title, {x0 + 6, y0 + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.37, kInk, 1,
                cv::LINE_AA);
  }
  return img;
}

}  // namespace headway::render
