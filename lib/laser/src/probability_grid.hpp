#pragma once
// A submap's probability grid (Cartographer style): grows to fit what is inserted, odds updates
// with a hit and a miss probability, each cell updated at most once per scan.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace headway::laser::internal {

class ProbabilityGrid {
 public:
  // unknown: the probability reported for cells never updated.
  ProbabilityGrid(double resolution, double prob_hit, double prob_miss, double prob_min,
                  double prob_max, float unknown);

  // Inserts a scan: origin, returns and clear-only end points in the grid's frame (metres).
  void Insert(const Eigen::Vector2d& origin, const std::vector<Eigen::Vector2d>& hits,
              const std::vector<Eigen::Vector2d>& clears);

  // Ends insertion: frees the per-cell scan stamps and crops the grid to the cells ever updated
  // (origin() moves by whole cells; every query by position answers as before). Insert must not
  // be called afterwards.
  void Finish();

  double resolution() const { return res_; }
  // Cell (0, 0)'s lower-left corner, metres; cells are [origin + i * res, + res).
  const Eigen::Vector2d& origin() const { return origin_; }
  int width() const { return w_; }
  int height() const { return h_; }
  // Probability at a cell; `unknown` outside or never updated.
  float At(int x, int y) const { return AtOr(x, y, unknown_); }
  // Probability at a cell, `unknown` outside or never updated.
  float AtOr(int x, int y, float unknown) const {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return unknown;
    const float p = p_[static_cast<std::size_t>(y) * w_ + x];
    return p > 0.0f ? p : unknown;
  }
  Eigen::Vector2i CellOf(const Eigen::Vector2d& p) const;
  float unknown() const { return unknown_; }
  // Memory held by the cells, bytes.
  std::size_t Bytes() const {
    return p_.capacity() * sizeof(float) + stamp_.capacity() * sizeof(std::uint32_t);
  }

 private:
  void Fit(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

  double res_;
  float odds_hit_, odds_miss_, p_min_, p_max_, unknown_;
  Eigen::Vector2d origin_{0.0, 0.0};
  int w_ = 0, h_ = 0;
  std::vector<float> p_;              // 0 = never updated
  std::vector<std::uint32_t> stamp_;  // last scan that updated the cell
  std::uint32_t scan_ = 0;
};

}  // namespace headway::laser::internal
