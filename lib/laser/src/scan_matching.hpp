#pragma once
// Scan-to-submap matching: a real-time correlative search in a small window, Ceres refinement on
// the bicubic-interpolated probability grid, and branch-and-bound correlative search over a wide
// window for loop closure (Olson 2009; Hess et al. 2016, Cartographer).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "headway/core/pose.hpp"
#include "probability_grid.hpp"

namespace headway::laser::internal {

struct Match {
  core::Pose2 pose;    // of the scan in the grid's frame
  double score = 0.0;  // mean probability of the points' cells
};

// Exhaustive search over ±linear (metres) and ±angular (radians) around `initial`, at the grid
// resolution and the angular step that moves the farthest point by one cell. The cells the
// candidates read are copied once into a crop of at most `max_crop_cells` (16 MB of floats by
// default); a larger span (a long range at a fine resolution) reads the grid itself. Either way
// the same scores and the same result.
inline constexpr std::int64_t kCorrelativeMaxCrop = std::int64_t{1} << 22;
Match CorrelativeSearch(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                        const core::Pose2& initial, double linear, double angular,
                        std::int64_t max_crop_cells = kCorrelativeMaxCrop);

struct RefineWeights {
  double occupied = 1.0;      // on the sum of (1 - P) over points (normalised by their count)
  double translation = 10.0;  // pull toward the initial pose (per metre)
  double rotation = 40.0;     // ... (per radian)
  // > 0: refine on the distance to the nearest occupied cell capped at this (metres) instead
  // of on the probabilities.
  double distance_cap = 0.0;
};

struct Refined {
  core::Pose2 pose;
  // Per point, the capped distance (metres) to the nearest occupied cell at `pose`, and its
  // gradient in the grid frame (unit length off a wall's own line, zero beyond the cap).
  std::vector<double> distance;
  std::vector<Eigen::Vector2d> gradient;
};

// Unit normals of a scan's returns (laser frame, in beam order, `beam_increment` radians apart):
// across the line fitted to each return and its neighbours in beam order (up to eight each side)
// as near as two returns either side on a surface seen at `max_incidence` radians from its
// normal; zero where fewer than five returns are that near, or the surface is seen more
// obliquely (a wall at a grazing angle, a lone post).
// With `line_rms`, also each normal's fit: the RMS distance (metres) of those returns from their
// line (0 where there is no normal).
std::vector<Eigen::Vector2d> ScanNormals(const std::vector<Eigen::Vector2d>& points,
                                         double beam_increment, double max_incidence,
                                         std::vector<double>* line_rms = nullptr);

struct Geometry {
  // Sum over the inliers of J J^T, J the gradient of the point-to-line distance over (x, y,
  // theta) of the pose in the grid frame: the match's information for unit variance per return.
  // It depends on the scan's own shape, not on the submap's rendering of it, so it is flat along
  // a corridor's length even where the submap's wall is dotted with gaps.
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  int inliers = 0;  // returns with a normal near a wall of the same direction
};

// At `pose`; inliers are the returns whose distance (from RefineWithCeres) is below
// `max_distance` (metres, below the field's cap) and whose normal lies within 45 degrees of the
// submap wall's (the distance field's gradient).
Geometry MatchGeometry(const std::vector<Eigen::Vector2d>& points,
                       const std::vector<Eigen::Vector2d>& normals,
                       const std::vector<double>& distance,
                       const std::vector<Eigen::Vector2d>& gradient, const core::Pose2& pose,
                       double max_distance);

// Ceres (dense QR, a few iterations) on the interpolated grid; `initial` also anchors the priors.
// The distances are capped at weights.distance_cap, or 0.3 m when the refinement runs on the
// probabilities.
Refined RefineWithCeres(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                        const core::Pose2& initial, const RefineWeights& weights);

// Distance (metres) from the centres of the cells [lo, hi] of a grid to the nearest occupied
// cell (p > 0.5), capped at `cap`; `cap` outside them. Walls up to `cap` beyond the crop count.
// Each occupied cell within `cap` stamps its squared distance in cells on the crop's cells
// within m = ceil(cap / resolution) + 1 along each axis, the nearest one winning: the exact
// Euclidean distance and the same floats as cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE),
// at a cost that goes with the walls' cells rather than the crop's. A crop with many occupied
// cells, or `transform`, takes the transform.
struct DistanceCrop {
  DistanceCrop(const ProbabilityGrid& grid, const Eigen::Vector2i& lo, const Eigen::Vector2i& hi,
               double cap, bool transform = false);
  float At(int x, int y) const {
    x -= x0;
    y -= y0;
    if (x < 0 || y < 0 || x >= w || y >= h) return cap;
    return d[static_cast<std::size_t>(y) * w + x];
  }
  int x0, y0, w, h;
  float cap;
  std::vector<float> d;  // row-major, x fastest
};

// Fraction of the points that fall on cells the grid has observed.
double KnownFraction(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
                     const core::Pose2& pose);

// Mean probability of the points' cells at `pose`, unknown cells counting as `unknown`.
double Score(const ProbabilityGrid& grid, const std::vector<Eigen::Vector2d>& points,
             const core::Pose2& pose, float unknown);

// A finished submap's max-filtered grids for branch and bound: level d holds, per cell, the
// maximum probability over the 2^d x 2^d cells above and right of it.
class BranchAndBoundMatcher {
 public:
  // Unknown cells count as `unknown` (low: a loop must overlap what the submap saw).
  BranchAndBoundMatcher(const ProbabilityGrid& grid, int levels, float unknown);
  // Best pose with score >= min_score within ±linear, ±angular of `center`, or score 0.
  Match Search(const std::vector<Eigen::Vector2d>& points, const core::Pose2& center, double linear,
               double angular, double min_score) const;
  // Memory held by the max-filtered levels, bytes.
  std::size_t Bytes() const {
    std::size_t b = 0;
    for (const Level& l : levels_) b += l.value.capacity();
    return b;
  }

 private:
  struct Level {
    int offset = 0;  // cells of padding below x = 0 and y = 0
    int width = 0, height = 0;
    std::vector<std::uint8_t> value;  // probability x 255
    std::uint8_t outside = 0;         // beyond the grid: the unknown probability
    int At(int x, int y) const {
      x += offset;
      y += offset;
      if (x < 0 || y < 0 || x >= width || y >= height) return outside;
      return value[static_cast<std::size_t>(y) * width + x];
    }
  };
  const ProbabilityGrid& grid_;
  std::vector<Level> levels_;
};

}  // namespace headway::laser::internal
