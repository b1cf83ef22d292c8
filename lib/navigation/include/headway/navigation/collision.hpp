#pragma once
// Exact footprint collision checking (nav2's collision-checker idea): the machine's footprint
// polygon at a pose against the lethal cells of a cost map, each cell taken as its full square,
// and against obstacle polygons. Used to gate every executed step of the local plan and to audit
// a run; the planner's own clearance field is a sampled approximation of the same quantity.
//
// Map frame, metres. Poses are (x, y, body yaw), yaw 0 = heading +Y (DESIGN.md); footprints are
// body-frame polygons (X right, Y forward).

#include <Eigen/Core>
#include <vector>

#include "headway/core/grid.hpp"

namespace headway::navigation {

using Polygon = std::vector<Eigen::Vector2d>;

// Whether p lies inside a simple polygon (even-odd rule; a point on the outline may go either
// way), and its distance to the outline.
bool PointInPolygon(const Polygon& polygon, const Eigen::Vector2d& p);
double DistanceToOutline(const Polygon& polygon, const Eigen::Vector2d& p);

// Signed distance between two simple polygons: the smallest distance between their outlines when
// they are apart (>= 0), and when they overlap minus the depth of the deepest vertex of one
// inside the other (at least 1 mm, so that an overlap is always < 0).
double PolygonDistance(const Polygon& a, const Polygon& b);

// The footprint's corners in the map frame at a pose.
Polygon FootprintAt(const Polygon& footprint, const Eigen::Vector3d& pose);

class CollisionChecker {
 public:
  // `static_costs`: the static layer (lethal cells are obstacles; unknown and free are not).
  // Distances beyond `cap` metres are reported as `cap`.
  CollisionChecker(const core::CostGrid& static_costs, Polygon footprint, double cap = 2.0);

  // Signed clearance (metres) of the footprint at `pose` to the static lethal cells and to the
  // given obstacle outlines (map frame): < 0 means the footprint overlaps one.
  double Clearance(const Eigen::Vector3d& pose, const std::vector<Polygon>& obstacles) const;

  // The smallest clearance over the motion from `from` to `to` (straight interpolation of x, y
  // and yaw), sampled so that no footprint point moves more than `step` metres between samples.
  double SweptClearance(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                        const std::vector<Polygon>& obstacles, double step = 0.02) const;

  const Polygon& footprint() const { return footprint_; }

 private:
  core::CostGrid costs_;  // a copy: the checker outlives temporaries
  Polygon footprint_;
  double cap_, radius_;  // radius_: the footprint's circumscribed radius about the body origin
  // Lethal cells with a non-lethal 4-neighbour (a footprint that overlaps lethal cells overlaps
  // one of these, or has a vertex in a lethal cell), bucketed in squares of bucket_ metres.
  double bucket_;
  int buckets_x_ = 0, buckets_y_ = 0;
  std::vector<std::vector<Eigen::Vector2i>> boundary_;
};

}  // namespace headway::navigation
