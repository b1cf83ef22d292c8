#include "probability_grid.hpp"

#include <algorithm>
#include <cmath>

#include "ray_trace.hpp"

namespace headway::laser::internal {
namespace {
float Odds(double p) { return static_cast<float>(p / (1.0 - p)); }
}  // namespace

ProbabilityGrid::ProbabilityGrid(double resolution, double prob_hit, double prob_miss,
                                 double prob_min, double prob_max, float unknown)
    : res_(resolution),
      odds_hit_(Odds(prob_hit)),
      odds_miss_(Odds(prob_miss)),
      p_min_(static_cast<float>(prob_min)),
      p_max_(static_cast<float>(prob_max)),
      unknown_(unknown) {}

Eigen::Vector2i ProbabilityGrid::CellOf(const Eigen::Vector2d& p) const {
  return CellIndex(p, origin_, res_);
}

void ProbabilityGrid::Fit(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const Eigen::Vector2d top = origin_ + res_ * Eigen::Vector2d(w_, h_);
  if (w_ > 0 && lo.x() >= origin_.x() && lo.y() >= origin_.y() && hi.x() < top.x() &&
      hi.y() < top.y()) {
    return;
  }
  // Grow with a margin so that a moving sensor does not reallocate every scan: 5 m, or a quarter
  // of the current extent, whichever is larger (a growing submap then reallocates O(log n)
  // times, not once every few scans; Finish crops the slack).
  const double margin = std::max(5.0, 0.25 * res_ * std::max(w_, h_));
  Eigen::Vector2d new_lo = lo.array() - margin, new_hi = hi.array() + margin;
  if (w_ > 0) {
    new_lo = new_lo.cwiseMin(origin_);
    new_hi = new_hi.cwiseMax(top);
  }
  const Eigen::Vector2i shift =
      ((new_lo - origin_) / res_).array().floor().cast<int>();  // <= 0 when grown
  const Eigen::Vector2d new_origin =
      w_ > 0 ? Eigen::Vector2d(origin_ + res_ * shift.cast<double>())
             : Eigen::Vector2d((new_lo / res_).array().floor().matrix() * res_);
  const int nw = static_cast<int>(std::ceil((new_hi.x() - new_origin.x()) / res_)) + 1;
  const int nh = static_cast<int>(std::ceil((new_hi.y() - new_origin.y()) / res_)) + 1;
  std::vector<float> p(static_cast<std::size_t>(nw) * nh, 0.0f);
  std::vector<std::uint32_t> stamp(p.size(), 0);
  const int ox = w_ > 0 ? -shift.x() : 0, oy = w_ > 0 ? -shift.y() : 0;
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      const std::size_t from = static_cast<std::size_t>(y) * w_ + x;
      const std::size_t to = static_cast<std::size_t>(y + oy) * nw + (x + ox);
      p[to] = p_[from];
      stamp[to] = stamp_[from];
    }
  }
  origin_ = new_origin;
  w_ = nw;
  h_ = nh;
  p_.swap(p);
  stamp_.swap(stamp);
}

void ProbabilityGrid::Finish() {
  std::vector<std::uint32_t>().swap(stamp_);
  // Crop to the cells ever updated: outside them every query reads `unknown` either way.
  int x0 = w_, y0 = h_, x1 = -1, y1 = -1;
  for (int y = 0; y < h_; ++y) {
    const float* row = p_.data() + static_cast<std::size_t>(y) * w_;
    for (int x = 0; x < w_; ++x) {
      if (row[x] > 0.0f) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = y;
    }
  }
  if (x1 < 0) return;  // nothing inserted
  const int nw = x1 - x0 + 1, nh = y1 - y0 + 1;
  if (nw == w_ && nh == h_) return;
  std::vector<float> p(static_cast<std::size_t>(nw) * nh);
  for (int y = 0; y < nh; ++y) {
    std::copy_n(p_.begin() + static_cast<std::ptrdiff_t>(y + y0) * w_ + x0, nw,
                p.begin() + static_cast<std::ptrdiff_t>(y) * nw);
  }
  origin_ += res_ * Eigen::Vector2d(x0, y0);
  w_ = nw;
  h_ = nh;
  p_.swap(p);
}

void ProbabilityGrid::Insert(const Eigen::Vector2d& origin,
                             const std::vector<Eigen::Vector2d>& hits,
                             const std::vector<Eigen::Vector2d>& clears) {
  Eigen::Vector2d lo = origin, hi = origin;
  for (const auto& p : hits) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const auto& p : clears) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  Fit(lo, hi);
  ++scan_;
  auto update = [&](int x, int y, float odds) {
    const std::size_t i = static_cast<std::size_t>(y) * w_ + x;
    if (stamp_[i] == scan_) return;
    stamp_[i] = scan_;
    float& p = p_[i];
    if (p <= 0.0f) {
      p = odds / (1.0f + odds);  // first observation: the sensor model's probability
    } else {
      const float o = p / (1.0f - p) * odds;
      p = o / (1.0f + o);
    }
    p = std::clamp(p, p_min_, p_max_);
  };
  const Eigen::Vector2i c0 = CellOf(origin);
  // Hits first so that a cell with a return this scan is not also cleared by a neighbour beam.
  for (const auto& q : hits) {
    const Eigen::Vector2i c = CellOf(q);
    update(c.x(), c.y(), odds_hit_);
  }
  auto clear_to = [&](const Eigen::Vector2d& q) {
    TraceCells(c0, CellOf(q), [&](int x, int y) { update(x, y, odds_miss_); });
  };
  for (const auto& q : hits) clear_to(ClearEnd(origin, q, res_));
  for (const auto& q : clears) clear_to(q);
}

}  // namespace headway::laser::internal
