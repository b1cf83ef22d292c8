#pragma once
// The design cross-section's outline in section coordinates, and where a point lies against it.
//
// Section coordinates (metres): `across` to the right of the design midline (horizontal), `up`
// above it (the midline is the floor's centre line, as roadway.yaml gives it), looking along
// increasing chainage. The outline runs from the floor's left corner to the right (floor), up the
// right wall, over the roof (a straight roof or an arch's arc) and down the left wall; `along` is
// the arc length from that corner.

#include <Eigen/Core>
#include <string>

#include "headway/core/roadway.hpp"

namespace headway::survey {

enum class OutlinePart { kFloor, kRightWall, kRoof, kLeftWall };
std::string PartName(OutlinePart part);  // floor, right wall, roof, left wall

class DesignOutline {
 public:
  explicit DesignOutline(const core::CrossSection& section);

  struct Nearest {
    double distance = 0.0;  // signed, metres: > 0 outside the design (over-break), < 0 inside
    double along = 0.0;     // of the nearest outline point, metres
    OutlinePart part = OutlinePart::kFloor;
  };
  Nearest Locate(const Eigen::Vector2d& across_up) const;

  Eigen::Vector2d PointAt(double along) const;
  Eigen::Vector2d NormalAt(double along) const;  // outward, unit
  OutlinePart PartAt(double along) const;
  // Degrees about the section's centre (half the height above the midline), 0 at the crown,
  // positive toward the right wall (clockwise looking along increasing chainage): 90 the right
  // wall, 180 the floor, -90 the left wall.
  double AngleAt(double along) const;

  double Length() const { return length_; }  // metres of outline
  double Area() const { return area_; }      // square metres inside the design
  const core::CrossSection& section() const { return section_; }

 private:
  core::CrossSection section_;
  bool arch_ = false;
  double hw_ = 0.0, wall_ = 0.0;          // half width; wall height (the arch's springing)
  double radius_ = 0.0, centre_z_ = 0.0;  // the arch's arc
  double a0_ = 0.0, a1_ = 0.0;            // the arc's angles (right, left), radians
  double roof_length_ = 0.0, length_ = 0.0, area_ = 0.0;
};

}  // namespace headway::survey
