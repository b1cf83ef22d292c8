#include "headway/eval/plot.hpp"

#include <fmt/printf.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace headway::eval {
namespace {

// 1, 2 or 5 times a power of ten, giving about `target` ticks over `span`.
double NiceStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

std::string TickLabel(double v, double step) {
  std::string buf;
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  buf = fmt::sprintf("%.*f", decimals, std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

}  // namespace

cv::Mat RenderAtePlot(const core::Trajectory& gt, const core::Trajectory& est, const AteResult& ate,
                      const PlotOptions& options) {
  const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kBlue(200, 80, 0), kRed(40, 40, 220),
      kGrey(200, 200, 200);
  cv::Mat image(options.height, options.width, CV_8UC3, kWhite);

  std::vector<Eigen::Vector2d> gt_xy, est_xy, err_from, err_to;
  for (const auto& p : gt) gt_xy.emplace_back(p.pose.translation().head<2>());
  for (const auto& p : est)
    est_xy.emplace_back(ate.alignment.Apply(p.pose.translation()).head<2>());
  for (const auto& [i, j] : ate.pairs) {
    err_from.emplace_back(gt[i].pose.translation().head<2>());
    err_to.emplace_back(ate.alignment.Apply(est[j].pose.translation()).head<2>());
  }
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto* list : {&gt_xy, &est_xy}) {
    for (const auto& p : *list) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (gt_xy.empty() && est_xy.empty()) lo = hi = Eigen::Vector2d::Zero();
  Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d(1e-3, 1e-3));
  lo -= 0.05 * span;
  hi += 0.05 * span;
  span = hi - lo;

  const int left = 90, right = 30, top = options.title.empty() ? 30 : 60, bottom = 70;
  const int plot_w = options.width - left - right, plot_h = options.height - top - bottom;
  const double scale = std::min(plot_w / span.x(), plot_h / span.y());  // pixels per metre
  // Centre the data in the plot area with equal scale on both axes.
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  const double half_w = 0.5 * plot_w / scale, half_h = 0.5 * plot_h / scale;
  lo = centre - Eigen::Vector2d(half_w, half_h);
  hi = centre + Eigen::Vector2d(half_w, half_h);
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(left + (p.x() - lo.x()) * scale)),
                     static_cast<int>(std::lround(top + (hi.y() - p.y()) * scale)));
  };

  const double step = NiceStep(std::max(hi.x() - lo.x(), hi.y() - lo.y()), 8);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (double x = std::ceil(lo.x() / step) * step; x <= hi.x(); x += step) {
    const cv::Point a = px({x, lo.y()}), b = px({x, hi.y()});
    cv::line(image, a, b, kGrey, 1);
    cv::putText(image, TickLabel(x, step), {a.x - 12, a.y + 20}, font, 0.45, kBlack, 1,
                cv::LINE_AA);
  }
  for (double y = std::ceil(lo.y() / step) * step; y <= hi.y(); y += step) {
    const cv::Point a = px({lo.x(), y}), b = px({hi.x(), y});
    cv::line(image, a, b, kGrey, 1);
    cv::putText(image, TickLabel(y, step), {a.x - 60, a.y + 5}, font, 0.45, kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(image, px({lo.x(), hi.y()}), px({hi.x(), lo.y()}), kBlack, 1);
  cv::putText(image, "x [m]", {left + plot_w / 2 - 20, options.height - 20}, font, 0.6, kBlack, 1,
              cv::LINE_AA);
  cv::putText(image, "y [m]", {10, top + plot_h / 2}, font, 0.6, kBlack, 1, cv::LINE_AA);
  if (!options.title.empty()) {
    cv::putText(image, options.title, {left, 35}, font, 0.7, kBlack, 1, cv::LINE_AA);
  }

  for (std::size_t k = 0; k < err_from.size(); ++k) {
    cv::line(image, px(err_from[k]), px(err_to[k]), kRed, 1, cv::LINE_AA);
  }
  auto polyline = [&](const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& colour) {
    for (std::size_t k = 1; k < pts.size(); ++k) {
      cv::line(image, px(pts[k - 1]), px(pts[k]), colour, 2, cv::LINE_AA);
    }
  };
  polyline(gt_xy, kBlack);
  polyline(est_xy, kBlue);

  // Legend, top-left inside the plot.
  const cv::Point origin(left + 12, top + 12);
  cv::rectangle(image, origin, origin + cv::Point(190, 78), kWhite, cv::FILLED);
  cv::rectangle(image, origin, origin + cv::Point(190, 78), kBlack, 1);
  const std::pair<const char*, cv::Scalar> entries[] = {
      {"ground truth", kBlack}, {"estimated", kBlue}, {"difference", kRed}};
  for (int k = 0; k < 3; ++k) {
    const cv::Point a = origin + cv::Point(10, 18 + 22 * k);
    cv::line(image, a, a + cv::Point(30, 0), entries[k].second, 2, cv::LINE_AA);
    cv::putText(image, entries[k].first, a + cv::Point(40, 5), font, 0.5, kBlack, 1, cv::LINE_AA);
  }

  return image;
}

}  // namespace headway::eval
