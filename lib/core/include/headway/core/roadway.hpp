#pragma once
// A roadway's design: the midline polyline and the cross-section, in the map frame. What the
// machine's deviation (chainage, lateral and vertical offset, heading error) is measured against.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "headway/core/pose.hpp"

namespace headway::core {

enum class SectionShape { kRectangle, kArch };

struct CrossSection {
  SectionShape shape = SectionShape::kRectangle;
  double width = 4.5;         // metres, wall to wall
  double height = 3.5;        // metres, floor to roof (to the crown for an arch)
  double arch_radius = 2.25;  // metres, radius of the roof arc of an arch section
};

// Where a point lies relative to the midline.
struct MidlineOffset {
  double chainage = 0.0;  // metres along the midline from its first point
  double lateral = 0.0;   // metres to the right of the midline (horizontal)
  double vertical = 0.0;  // metres above the midline
  double heading = 0.0;   // radians, yaw of the midline there (body-angle convention: 0 = +Y)
  double grade = 0.0;     // radians, pitch of the midline there (> 0 rising)
};

class RoadwayDesign {
 public:
  RoadwayDesign() = default;
  // At least two distinct points; the floor centre line of the roadway (metres, map frame).
  RoadwayDesign(std::vector<Eigen::Vector3d> midline, CrossSection section);

  const std::vector<Eigen::Vector3d>& midline() const { return midline_; }
  const CrossSection& section() const { return section_; }
  double Length() const { return chainage_.empty() ? 0.0 : chainage_.back(); }

  // Point on the midline at a chainage (clamped to [0, Length]).
  Eigen::Vector3d PointAt(double chainage) const;
  // Unit tangent (forward, along increasing chainage) at a chainage.
  Eigen::Vector3d TangentAt(double chainage) const;
  // Offset of `p` from the nearest point of the midline.
  MidlineOffset Locate(const Eigen::Vector3d& p) const;
  // The same over the segments `segments` only (indices into the midline, ascending; segment i
  // runs from point i to i + 1): for callers that know which segments can be nearest.
  MidlineOffset LocateAmong(const Eigen::Vector3d& p,
                            const std::vector<std::size_t>& segments) const;
  // A segment that may be nearest, with a lower bound (metres) on its horizontal distance from
  // the points it is listed for.
  struct Candidate {
    std::size_t segment;
    double min_distance;
  };
  // LocateAmong over candidates listed by ascending min_distance: the search stops at the first
  // whose bound exceeds the nearest distance found, with the same result as LocateAmong over all
  // of them (equally near segments go to the lower index).
  MidlineOffset LocateNearestFirst(const Eigen::Vector3d& p,
                                   const std::vector<Candidate>& candidates) const;
  std::size_t Segments() const { return midline_.empty() ? 0 : midline_.size() - 1; }

 private:
  std::size_t SegmentAt(double chainage) const;
  // Squared horizontal distance from p to segment i, and the segment's fraction f at its nearest
  // point.
  double SquaredDistanceTo(const Eigen::Vector3d& p, std::size_t i, double* f) const;
  // The offsets of p from the point at fraction f of segment i.
  MidlineOffset OffsetOn(const Eigen::Vector3d& p, std::size_t i, double f) const;

  std::vector<Eigen::Vector3d> midline_;
  std::vector<double> chainage_;  // cumulative length at each midline point
  CrossSection section_;
};

// The body pose as the paper reports it: yaw, pitch, roll (degrees; R = Rz(yaw) Rx(pitch)
// Ry(roll)) and position, and, with a design, the deviation from the midline.
struct BodyPoseReport {
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // metres
  bool has_deviation = false;
  MidlineOffset offset;            // chainage, lateral, vertical (metres) and midline heading
  double heading_error_deg = 0.0;  // body yaw minus the midline's heading, (-180, 180]
};

// `design` may be null (no deviation).
BodyPoseReport ReportBodyPose(const Pose3& T_map_body, const RoadwayDesign* design);

std::string SectionShapeName(SectionShape shape);
std::optional<SectionShape> ParseSectionShape(const std::string& name);

// An obstacle for the planning tests: a polygon (or a disc) that appears, moves and vanishes.
struct Obstacle {
  std::string id;
  std::vector<Eigen::Vector2d> polygon;  // metres, relative to `position`; empty for a disc
  double radius = 0.0;                   // metres, for a disc
  Eigen::Vector2d position{0.0, 0.0};    // map frame, metres, at time `appear`
  double appear = 0.0;                   // seconds
  double vanish = 1e9;                   // seconds
  Eigen::Vector2d velocity{0.0, 0.0};    // metres per second
};

}  // namespace headway::core
