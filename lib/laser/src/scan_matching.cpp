#include "scan_matching.hpp"

#include <ceres/ceres.h>
#include <ceres/cubic_interpolation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <opencv2/imgproc.hpp>

namespace headway::laser::internal {
namespace {

// The angle that moves the farthest point (at most `max_range` away) by one cell.
double AngularStep(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                   double max_range = 1e9) {
  double r = 0.0;
  for (const auto& p : points) r = std::max(r, std::min(max_range, p.norm()));
  r = std::max(r, 3.0 * grid.resolution());
  return std::acos(1.0 - grid.resolution() * grid.resolution() / (2.0 * r * r));
}

// Cells of the points rotated by theta about the origin and moved by t (metres, grid frame).
void DiscretizePoints(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                      double theta, const Eigen::Vector2d& t, std::vector<Eigen::Vector2i>& out) {
  const double c = std::cos(theta), s = std::sin(theta);
  out.clear();
  for (const auto& p : points) {
    out.push_back(grid.CellOf(Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y()) + t));
  }
}

// The probability grid as Ceres's interpolator reads it (row = y, column = x).
struct GridAdapter {
  enum { DATA_DIMENSION = 1 };
  const ProbabilityGrid* grid;
  void GetValue(int row, int col, double* f) const { *f = grid->At(col, row); }
};

// Operations a cell of OpenCV's exact transform takes, about (its passes over every cell):
// DistanceCrop stamps only while (2m + 1)^2 per occupied cell cost less, i.e. up to 9 % of the
// cells occupied at a 0.3 m cap and 5 cm cells. The values are the same either way.
constexpr double kTransformOpsPerCell = 20.0;

struct DistanceAdapter {
  enum { DATA_DIMENSION = 1 };
  const DistanceCrop* crop;
  void GetValue(int row, int col, double* f) const { *f = crop->At(col, row); }
};

// Residual per point of a scan at pose (x, y, theta) on a field read through `Adapter`
// (bicubic; cell centres at integer + 0.5 in cell units):
// - the probability grid, residual 1 - P (Cartographer's occupied-space cost);
// - the capped distance to the nearest occupied cell, residual d (the likelihood field of Thrun
//   et al.; the cap keeps points far from any wall from being dragged).
template <typename Adapter>
struct PointsOnFieldCost {
  PointsOnFieldCost(Adapter adapter, const ProbabilityGrid& grid,
                    const std::vector<Eigen::Vector2d>& points, double scale, bool one_minus)
      : adapter(adapter),
        interpolator(this->adapter),
        grid(grid),
        points(points),
        scale(scale),
        one_minus(one_minus) {}
  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    const T c = ceres::cos(pose[2]), s = ceres::sin(pose[2]);
    const double inv = 1.0 / grid.resolution();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const T x = c * points[i].x() - s * points[i].y() + pose[0];
      const T y = s * points[i].x() + c * points[i].y() + pose[1];
      T v;
      interpolator.Evaluate((y - grid.origin().y()) * inv - 0.5,
                            (x - grid.origin().x()) * inv - 0.5, &v);
      residual[i] = scale * (one_minus ? T(1.0) - v : v);
    }
    return true;
  }
  Adapter adapter;
  ceres::BiCubicInterpolator<Adapter> interpolator;
  const ProbabilityGrid& grid;
  const std::vector<Eigen::Vector2d>& points;
  double scale;
  bool one_minus;
};

struct PriorCost {
  PriorCost(const core::Pose2& p, double wt, double wr) : p0(p), wt(wt), wr(wr) {}
  template <typename T>
  bool operator()(const T* const pose, T* residual) const {
    residual[0] = wt * (pose[0] - p0.x());
    residual[1] = wt * (pose[1] - p0.y());
    residual[2] = wr * (pose[2] - p0.theta());
    return true;
  }
  core::Pose2 p0;
  double wt, wr;
};

// out[i] = sum over k in order of at_k[i], at_k = base + index[k] + row, for i < W: W sums
// side by side in registers, each in the points' order.
template <int W>
void SumColumnsOf(const float* base, const std::int64_t* index, std::size_t n, std::int64_t row,
                  double* out) {
  double s[W] = {};
  for (std::size_t k = 0; k < n; ++k) {
    const float* at = base + (index[k] + row);
    for (int i = 0; i < W; ++i) s[i] += at[i];
  }
  for (int i = 0; i < W; ++i) out[i] = s[i];
}

void SumColumns(const float* base, const std::int64_t* index, std::size_t n, std::int64_t row,
                std::size_t width, double* out) {
  using Kernel = void (*)(const float*, const std::int64_t*, std::size_t, std::int64_t, double*);
  static constexpr Kernel kBy[] = {SumColumnsOf<1>, SumColumnsOf<2>, SumColumnsOf<3>,
                                   SumColumnsOf<4>, SumColumnsOf<5>, SumColumnsOf<6>,
                                   SumColumnsOf<7>, SumColumnsOf<8>};
  kBy[std::clamp<std::size_t>(width, 1, 8) - 1](base, index, n, row, out);
}

}  // namespace

DistanceCrop::DistanceCrop(const ProbabilityGrid& grid, const Eigen::Vector2i& lo,
                           const Eigen::Vector2i& hi, double cap, bool transform)
    : x0(lo.x()),
      y0(lo.y()),
      w(hi.x() - lo.x() + 1),
      h(hi.y() - lo.y() + 1),
      cap(static_cast<float>(cap)) {
  const int m = static_cast<int>(std::ceil(cap / grid.resolution())) + 1;
  const int pw = w + 2 * m, ph = h + 2 * m;  // the crop and its margin
  std::vector<Eigen::Vector2i> occupied;     // in the padded crop's cells
  for (int y = 0; y < ph; ++y) {
    for (int x = 0; x < pw; ++x) {
      if (grid.AtOr(x0 - m + x, y0 - m + y, 0.0f) > 0.5f) occupied.emplace_back(x, y);
    }
  }
  d.resize(static_cast<std::size_t>(w) * h);
  const float res = static_cast<float>(grid.resolution());
  const double stamps = static_cast<double>(occupied.size()) * (2 * m + 1) * (2 * m + 1);
  if (transform || stamps > kTransformOpsPerCell * pw * ph) {
    cv::Mat free_mask(ph, pw, CV_8UC1, cv::Scalar(255));
    for (const Eigen::Vector2i& c : occupied) free_mask.at<std::uint8_t>(c.y(), c.x()) = 0;
    cv::Mat dist;
    cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    for (int y = 0; y < h; ++y) {
      const float* row = dist.ptr<float>(y + m);
      for (int x = 0; x < w; ++x) {
        d[static_cast<std::size_t>(y) * w + x] = std::min(this->cap, row[x + m] * res);
      }
    }
    return;
  }
  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<int> squared(d.size(), kNone);  // cells squared to the nearest occupied cell
  for (const Eigen::Vector2i& c : occupied) {
    // The crop's cells (x, y) = c - m + offset, offsets within m along each axis.
    for (int y = std::max(0, c.y() - 2 * m); y <= std::min(h - 1, c.y()); ++y) {
      const int dy = c.y() - m - y;
      int* row = squared.data() + static_cast<std::size_t>(y) * w;
      for (int x = std::max(0, c.x() - 2 * m); x <= std::min(w - 1, c.x()); ++x) {
        const int dx = c.x() - m - x;
        row[x] = std::min(row[x], dx * dx + dy * dy);
      }
    }
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    d[i] = squared[i] == kNone
               ? this->cap
               : std::min(this->cap, std::sqrt(static_cast<float>(squared[i])) * res);
  }
}

double KnownFraction(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                     const core::Pose2& pose) {
  if (points.empty()) return 0.0;
  std::size_t known = 0;
  for (const auto& p : points) {
    const Eigen::Vector2i c = grid.CellOf(pose * p);
    known += grid.AtOr(c.x(), c.y(), -1.0f) >= 0.0f;
  }
  return static_cast<double>(known) / points.size();
}

double Score(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
             const core::Pose2& pose, float unknown) {
  if (points.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2i c = grid.CellOf(pose * p);
    sum += grid.AtOr(c.x(), c.y(), unknown);
  }
  return sum / points.size();
}

Match CorrelativeSearch(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                        const core::Pose2& initial, double linear, double angular,
                        std::int64_t max_crop_cells) {
  Match best{initial, Score(grid, points, initial, grid.unknown())};
  if (points.empty()) return best;
  const double step = AngularStep(grid, points);
  const int n_angles = static_cast<int>(std::ceil(angular / step));
  const int n_cells = static_cast<int>(std::ceil(linear / grid.resolution()));
  // Every angle's cells first, and the box they span.
  std::vector<std::vector<Eigen::Vector2i>> cells(static_cast<std::size_t>(2 * n_angles + 1));
  Eigen::Vector2i lo = Eigen::Vector2i::Constant(std::numeric_limits<int>::max()), hi = -lo;
  for (int a = -n_angles; a <= n_angles; ++a) {
    auto& c = cells[static_cast<std::size_t>(a + n_angles)];
    DiscretizePoints(grid, points, initial.theta() + a * step, initial.translation(), c);
    for (const auto& q : c) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  // The grid's values (`unknown` where never updated or outside) over that box widened by the
  // window, copied once: each candidate then reads a cell by one offset into it, with no bounds
  // check. The same values summed in the same order as ProbabilityGrid::At, so the same scores.
  // A box beyond max_crop_cells reads the grid itself.
  const Eigen::Vector2i origin = lo - Eigen::Vector2i::Constant(n_cells);
  const std::int64_t crop_w = static_cast<std::int64_t>(hi.x()) - lo.x() + 1 + 2 * n_cells;
  const std::int64_t crop_h = static_cast<std::int64_t>(hi.y()) - lo.y() + 1 + 2 * n_cells;
  const bool cropped = crop_w <= max_crop_cells && crop_h <= max_crop_cells &&
                       crop_w * crop_h <= max_crop_cells;  // each side first: no overflow
  std::vector<float> crop;
  if (cropped) {
    crop.resize(static_cast<std::size_t>(crop_w * crop_h));
    for (std::int64_t y = 0; y < crop_h; ++y) {
      for (std::int64_t x = 0; x < crop_w; ++x) {
        crop[static_cast<std::size_t>(y * crop_w + x)] =
            grid.At(origin.x() + static_cast<int>(x), origin.y() + static_cast<int>(y));
      }
    }
  }
  std::vector<std::int64_t> index(points.size());
  std::vector<double> sums(static_cast<std::size_t>(2 * n_cells + 1));
  const double inv_n = 1.0 / points.size();
  for (int a = -n_angles; a <= n_angles; ++a) {
    const double theta = initial.theta() + a * step;
    const auto& c = cells[static_cast<std::size_t>(a + n_angles)];
    if (cropped) {
      for (std::size_t k = 0; k < c.size(); ++k) {
        index[k] =
            (static_cast<std::int64_t>(c[k].y()) - origin.y()) * crop_w + (c[k].x() - origin.x());
      }
    }
    for (int dy = -n_cells; dy <= n_cells; ++dy) {
      // The row's candidates summed side by side, each over the points in their order: the
      // same sums, without one long chain of dependent additions.
      std::fill(sums.begin(), sums.end(), 0.0);
      if (cropped) {
        const std::int64_t row = dy * crop_w - n_cells;
        for (std::size_t j = 0; j < sums.size(); j += 8) {
          SumColumns(crop.data() + j, index.data(), c.size(), row,
                     std::min<std::size_t>(8, sums.size() - j), sums.data() + j);
        }
      } else {
        for (int dx = -n_cells; dx <= n_cells; ++dx) {
          double& sum = sums[static_cast<std::size_t>(dx + n_cells)];
          for (const auto& q : c) sum += grid.At(q.x() + dx, q.y() + dy);
        }
      }
      for (int dx = -n_cells; dx <= n_cells; ++dx) {
        const double score = sums[static_cast<std::size_t>(dx + n_cells)] * inv_n;
        // Ties keep the candidate nearest the prior (visited first from the centre outwards
        // is not guaranteed, so compare distances).
        if (score > best.score + 1e-9) {
          best.score = score;
          best.pose = core::Pose2(initial.x() + dx * grid.resolution(),
                                  initial.y() + dy * grid.resolution(), theta);
        }
      }
    }
  }
  return best;
}

Refined RefineWithCeres(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                        const core::Pose2& initial, const RefineWeights& w) {
  Refined out;
  out.pose = initial;
  if (points.empty()) return out;
  double pose[3] = {initial.x(), initial.y(), initial.theta()};
  ceres::Problem problem;
  const double scale = w.occupied / std::sqrt(static_cast<double>(points.size()));
  // The distance field around the points at the initial pose, with room to move: the cost when
  // distance_cap > 0, and the Hessian always.
  constexpr double kHessianCap = 0.3;  // metres, when the cost is on the probabilities
  const double cap = w.distance_cap > 0.0 ? w.distance_cap : kHessianCap;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector2d q = initial * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(0.5);
  const DistanceCrop crop(grid, grid.CellOf(lo - margin), grid.CellOf(hi + margin), cap);
  using DistanceCost = PointsOnFieldCost<DistanceAdapter>;
  // Unscaled residuals (metres), for the Hessian; owned here, not by the problem.
  const ceres::AutoDiffCostFunction<DistanceCost, ceres::DYNAMIC, 3> distance(
      new DistanceCost(DistanceAdapter{&crop}, grid, points, 1.0, false),
      static_cast<int>(points.size()));
  if (w.distance_cap > 0.0) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<DistanceCost, ceres::DYNAMIC, 3>(
            new DistanceCost(DistanceAdapter{&crop}, grid, points, scale / cap, false),
            static_cast<int>(points.size())),
        nullptr, pose);
  } else {
    using Cost = PointsOnFieldCost<GridAdapter>;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Cost, ceres::DYNAMIC, 3>(
                                 new Cost(GridAdapter{&grid}, grid, points, scale, true),
                                 static_cast<int>(points.size())),
                             nullptr, pose);
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 3, 3>(
                               new PriorCost(initial, w.translation, w.rotation)),
                           nullptr, pose);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 20;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.pose = core::Pose2(pose[0], pose[1], pose[2]);

  const std::size_t n = points.size();
  out.distance.assign(n, cap);
  std::vector<double> jacobian(3 * n, 0.0);
  const double* parameters[] = {pose};
  double* jacobians[] = {jacobian.data()};
  distance.Evaluate(parameters, out.distance.data(), jacobians);
  out.gradient.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.gradient[i] = {jacobian[3 * i], jacobian[3 * i + 1]};
  return out;
}

std::vector<Eigen::Vector2d> ScanNormals(const std::vector<Eigen::Vector2d>& points,
                                         double beam_increment, double max_incidence,
                                         std::vector<double>* line_rms) {
  // Neighbours in beam order each side, and how many returns a fit needs: a line through 1 cm
  // range noise over a few centimetres of wall would point anywhere, and its random component
  // along a corridor would read as information there.
  constexpr std::size_t kSide = 8;
  constexpr int kMinPoints = 5;
  constexpr double kMinRadius = 0.05;  // metres: the range noise, a few times over
  const double spread = 2.0 * std::abs(beam_increment) / std::cos(max_incidence);
  const std::size_t n = points.size();
  std::vector<Eigen::Vector2d> normals(n, Eigen::Vector2d::Zero());
  if (line_rms) line_rms->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    // Two returns either side on one surface seen at most max_incidence from its normal lie
    // within this of the return.
    const double radius = std::max(kMinRadius, spread * points[i].norm());
    const double r2 = radius * radius;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int count = 0;
    const std::size_t lo = i >= kSide ? i - kSide : 0, hi = std::min(n - 1, i + kSide);
    for (std::size_t j = lo; j <= hi; ++j) {
      if ((points[j] - points[i]).squaredNorm() > r2) continue;
      mean += points[j];
      ++count;
    }
    if (count < kMinPoints) continue;
    mean /= count;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (std::size_t j = lo; j <= hi; ++j) {
      if ((points[j] - points[i]).squaredNorm() > r2) continue;
      const Eigen::Vector2d d = points[j] - mean;
      cov += d * d.transpose();
    }
    // Smallest eigenvector of the 2x2 scatter: across the line.
    const double a = cov(0, 0), b = cov(0, 1), c = cov(1, 1);
    const double theta = 0.5 * std::atan2(2.0 * b, a - c);  // major axis
    const Eigen::Vector2d normal(-std::sin(theta), std::cos(theta));
    // Seen more obliquely than max_incidence: a grazing return, no normal.
    if (std::abs(normal.dot(points[i].normalized())) < std::cos(max_incidence)) continue;
    normals[i] = normal;
    if (line_rms) {
      // The scatter across the line: its smallest eigenvalue, per point.
      const double across = 0.5 * (a + c) - std::sqrt(0.25 * (a - c) * (a - c) + b * b);
      (*line_rms)[i] = std::sqrt(std::max(0.0, across) / count);
    }
  }
  return normals;
}

Geometry MatchGeometry(const std::vector<Eigen::Vector2d>& points,
                       const std::vector<Eigen::Vector2d>& normals,
                       const std::vector<double>& distance,
                       const std::vector<Eigen::Vector2d>& gradient, const core::Pose2& pose,
                       double max_distance) {
  Geometry g;
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& m = normals[i];
    if ((m.x() == 0.0 && m.y() == 0.0) || !(distance[i] < max_distance)) continue;
    const Eigen::Vector2d n(c * m.x() - s * m.y(), s * m.x() + c * m.y());
    // Off the wall's own line the field's gradient is the submap wall's normal: a return whose
    // surface turns another way than the wall it lies near (the side of a niche the submap does
    // not have) is no inlier.
    const double slope = gradient[i].norm();
    if (slope > 0.5 && std::abs(n.dot(gradient[i])) < std::cos(M_PI / 4.0) * slope) continue;
    const Eigen::Vector2d& p = points[i];
    const Eigen::Vector2d dp(-s * p.x() - c * p.y(), c * p.x() - s * p.y());  // d(R p)/dtheta
    const Eigen::Vector3d J(n.x(), n.y(), n.dot(dp));
    g.hessian += J * J.transpose();
    ++g.inliers;
  }
  return g;
}

BranchAndBoundMatcher::BranchAndBoundMatcher(const ProbabilityGrid& grid, int levels, float unknown)
    : grid_(grid) {
  Level base;
  base.outside = static_cast<std::uint8_t>(std::lround(255.0f * unknown));
  base.width = grid.width();
  base.height = grid.height();
  base.value.resize(static_cast<std::size_t>(base.width) * base.height);
  for (int y = 0; y < base.height; ++y) {
    for (int x = 0; x < base.width; ++x) {
      base.value[static_cast<std::size_t>(y) * base.width + x] =
          static_cast<std::uint8_t>(std::lround(255.0f * grid.AtOr(x, y, unknown)));
    }
  }
  const std::uint8_t base_outside = base.outside;
  levels_.push_back(std::move(base));
  // Scratch for the pass along x, sized for the last level and reused by every level.
  const int last_offset = (1 << (levels - 1)) - 1, last_h = levels > 1 ? 1 << (levels - 2) : 0;
  std::vector<std::uint8_t> along_x(static_cast<std::size_t>(grid.width() + last_offset) *
                                    static_cast<std::size_t>(grid.height() + last_offset + last_h));
  std::vector<std::uint8_t> padded;
  for (int d = 1; d < levels; ++d) {
    const Level& prev = levels_.back();
    const int h = 1 << (d - 1);
    Level next;
    next.outside = base_outside;
    next.offset = (1 << d) - 1;
    next.width = grid.width() + next.offset;
    next.height = grid.height() + next.offset;
    // Cell (x, y) holds the maximum of prev at (g, g), (g + h, g), (g, g + h), (g + h, g + h)
    // with g = (x, y) - offset: first along x for every prev row needed, then along y. In prev's
    // own indices (its offset is h - 1 less) the pair along x is x - h and x: a row copied into
    // `padded` behind h cells of `outside` reads them at x and x + h.
    const auto nw = static_cast<std::size_t>(next.width);
    const auto pw = static_cast<std::size_t>(prev.width);
    padded.assign(pw + 2 * static_cast<std::size_t>(h), base_outside);
    for (int r = 0; r < next.height + h; ++r) {
      const int py = r - next.offset + prev.offset;
      std::uint8_t* row = along_x.data() + static_cast<std::size_t>(r) * nw;
      if (py < 0 || py >= prev.height) {
        std::fill(row, row + nw, base_outside);
        continue;
      }
      std::copy_n(prev.value.data() + static_cast<std::size_t>(py) * pw, pw, padded.data() + h);
      for (std::size_t x = 0; x < nw; ++x) row[x] = std::max(padded[x], padded[x + h]);
    }
    next.value.resize(nw * static_cast<std::size_t>(next.height));
    for (int y = 0; y < next.height; ++y) {
      const std::uint8_t* a = along_x.data() + static_cast<std::size_t>(y) * nw;
      const std::uint8_t* b = along_x.data() + static_cast<std::size_t>(y + h) * nw;
      std::uint8_t* out = next.value.data() + static_cast<std::size_t>(y) * nw;
      for (std::size_t x = 0; x < nw; ++x) out[x] = std::max(a[x], b[x]);
    }
    levels_.push_back(std::move(next));
  }
}

Match BranchAndBoundMatcher::Search(const std::vector<Eigen::Vector2d>& points,
                                    const core::Pose2& center, double linear, double angular,
                                    double min_score) const {
  Match best{center, 0.0};
  if (points.empty()) return best;
  const double step = AngularStep(grid_, points, 10.0);
  const int n_angles = static_cast<int>(std::ceil(angular / step));
  const int window = static_cast<int>(std::ceil(linear / grid_.resolution()));
  const int top = static_cast<int>(levels_.size()) - 1;
  std::vector<std::vector<Eigen::Vector2i>> rotated(2 * n_angles + 1);
  for (int a = -n_angles; a <= n_angles; ++a) {
    DiscretizePoints(grid_, points, center.theta() + a * step, center.translation(),
                     rotated[a + n_angles]);
  }
  struct Candidate {
    int angle, dx, dy;
    double score;
  };
  // A point that lies beyond the grid at every level for every candidate of the window (a scan
  // reaches past its submap) reads `outside` whatever the candidate: it is counted once per
  // rotation and not looked up (the scores are integer sums, so they are the same). Level d reads
  // cell p + shift + offset_d of a grid of size + offset_d cells, with offset_d < 2^top and
  // shifts within [-window, window].
  const int stride = 1 << top;
  std::vector<int> always_outside(rotated.size(), 0);
  for (auto& points_a : rotated) {
    const auto a = static_cast<std::size_t>(&points_a - rotated.data());
    const auto beyond = [&](const Eigen::Vector2i& p) {
      return p.x() + window + stride - 1 < 0 || p.y() + window + stride - 1 < 0 ||
             p.x() - window >= grid_.width() || p.y() - window >= grid_.height();
    };
    const auto kept = std::remove_if(points_a.begin(), points_a.end(), beyond);
    always_outside[a] = static_cast<int>(points_a.end() - kept);
    points_a.erase(kept, points_a.end());
  }
  // Each rotation's cell bounding box: a candidate whose shifted box lies inside a level reads
  // it without bounds checks (the same values either way).
  std::vector<Eigen::Vector2i> box_lo(rotated.size()), box_hi(rotated.size());
  for (std::size_t a = 0; a < rotated.size(); ++a) {
    Eigen::Vector2i lo(0, 0), hi(-1, -1);  // no point left: every candidate is in bounds
    if (!rotated[a].empty()) lo = hi = rotated[a].front();
    for (const auto& p : rotated[a]) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    box_lo[a] = lo;
    box_hi[a] = hi;
  }
  const double inv_n = 1.0 / (255.0 * points.size());
  auto score = [&](int level, Candidate& c) {
    const Level& l = levels_[static_cast<std::size_t>(level)];
    const auto a = static_cast<std::size_t>(c.angle);
    const int dx = c.dx + l.offset, dy = c.dy + l.offset;
    int sum = always_outside[a] * l.outside;
    if (box_lo[a].x() + dx >= 0 && box_lo[a].y() + dy >= 0 && box_hi[a].x() + dx < l.width &&
        box_hi[a].y() + dy < l.height) {
      const std::uint8_t* v = l.value.data();
      for (const auto& p : rotated[a]) {
        sum += v[static_cast<std::size_t>(p.y() + dy) * static_cast<std::size_t>(l.width) +
                 static_cast<std::size_t>(p.x() + dx)];
      }
    } else {
      // Level::At inlined, one unsigned comparison per axis: a scan reaching past the submap puts
      // most candidates here (half of a loop search's time on freiburg-079). Tried and slower:
      // masks instead of the branch, and reading the points `window` cells inside the grid
      // unchecked for every candidate.
      const std::uint8_t* v = l.value.data();
      const auto w = static_cast<unsigned>(l.width), h = static_cast<unsigned>(l.height);
      for (const auto& p : rotated[a]) {
        const auto x = static_cast<unsigned>(p.x() + dx), y = static_cast<unsigned>(p.y() + dy);
        const bool inside = x < w && y < h;
        const std::size_t i = inside ? static_cast<std::size_t>(y) * w + x : 0;
        const int cell = v[i];
        sum += inside ? cell : l.outside;
      }
    }
    c.score = sum * inv_n;
  };
  // Equal scores (a corridor's ridge scores the same all along it) go to the candidate nearest
  // the window's centre, the prior, not to one end of the window.
  auto by_score = [n_angles](const Candidate& a, const Candidate& b) {
    if (a.score != b.score) return a.score > b.score;
    const int da = a.dx * a.dx + a.dy * a.dy, db = b.dx * b.dx + b.dy * b.dy;
    if (da != db) return da < db;
    const int ta = std::abs(a.angle - n_angles), tb = std::abs(b.angle - n_angles);
    if (ta != tb) return ta < tb;
    if (a.angle != b.angle) return a.angle < b.angle;
    if (a.dx != b.dx) return a.dx < b.dx;
    return a.dy < b.dy;
  };
  std::vector<Candidate> roots;
  for (int a = 0; a < static_cast<int>(rotated.size()); ++a) {
    for (int dy = -window; dy <= window; dy += stride) {
      for (int dx = -window; dx <= window; dx += stride) {
        Candidate c{a, dx, dy, 0.0};
        score(top, c);
        roots.push_back(c);
      }
    }
  }
  std::sort(roots.begin(), roots.end(), by_score);
  double best_score = min_score;
  Candidate best_candidate{-1, 0, 0, 0.0};
  // Depth-first: children in score order, pruned by the bound of the best leaf so far.
  std::function<void(int, const std::vector<Candidate>&)> descend =
      [&](int level, const std::vector<Candidate>& candidates) {
        for (const Candidate& c : candidates) {
          if (c.score <= best_score) return;  // sorted: the rest are no better
          if (level == 0) {
            best_score = c.score;
            best_candidate = c;
            return;
          }
          const int h = 1 << (level - 1);
          std::vector<Candidate> children;
          for (int oy : {0, h}) {
            for (int ox : {0, h}) {
              Candidate child{c.angle, c.dx + ox, c.dy + oy, 0.0};
              if (child.dx > window || child.dy > window) continue;
              score(level - 1, child);
              children.push_back(child);
            }
          }
          std::sort(children.begin(), children.end(), by_score);
          descend(level - 1, children);
        }
      };
  descend(top, roots);
  if (best_candidate.angle < 0) return best;
  best.score = best_score;
  best.pose = core::Pose2(center.x() + best_candidate.dx * grid_.resolution(),
                          center.y() + best_candidate.dy * grid_.resolution(),
                          center.theta() + (best_candidate.angle - n_angles) * step);
  return best;
}

}  // namespace headway::laser::internal
