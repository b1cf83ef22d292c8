#pragma once
// Cross-section profiles of the mapped roadway against its design: over-break (rock cut beyond
// the design outline) and under-break (rock left standing inside it), as tunnel survey packages
// report them from scans.
//
// Frames and units: map points in the map frame (metres); sections are vertical planes
// perpendicular to the design midline's horizontal tangent, at profile chainages (metres along
// the midline from the map origin's projection, negative behind it). In a section, points are in
// section coordinates (DesignOutline: across, up). Distances are signed along the outline's
// outward normal: > 0 over-break, < 0 under-break.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "headway/core/roadway.hpp"
#include "headway/survey/outline.hpp"

namespace headway::survey {

struct ProfileOptions {
  double every = 0.5;  // metres of chainage between sections
  double slice = 0.1;  // metres: a section holds the points within ±slice/2 of its plane
  // The measured outline: the design outline cut into bins of this many metres; a bin with at
  // least min_bin_points points is observed, its surface the outermost layer of them (below).
  double bin = 0.1;
  int min_bin_points = 5;
  // A layer: signed distances no farther than `layer_gap` apart (metres; the depth noise of an
  // RGB-D camera at 2-4 m is 1-3 cm). A bin's surface is the median of its outermost layer of at
  // least min_bin_points points: rock seen past a cable or a pipe in front of it is the rock,
  // and a few stray points beyond it are no layer.
  double layer_gap = 0.05;
  // Metres of outline: the measured outline is the running median of the bins over this length,
  // so that what is narrower along the outline than half of it is no break but a fixture (a
  // cable tray, a pipe, a roof bolt's plate, mesh). A roadheader's cutting head is 0.7-1.1 m
  // across: what it cuts too far or too short is wider than that.
  double fixture_width = 0.5;
  // Stray points: a point counts where at least `min_neighbours` others within `neighbour_radius`
  // (metres, in the section) have a signed distance within `layer_gap` of its own.
  double neighbour_radius = 0.1;
  int min_neighbours = 3;
  // Degrees: a point whose neighbourhood (within neighbour_radius) runs more than this across
  // the outline is on an object's face (equipment on the floor, a tray's underside), not on a
  // break, whose surface follows the design's. 60: a corner's neighbourhood (45) stays.
  double max_face_angle = 60.0;
  // Metres beyond the design a point may lie and still be the roadway's wall (farther: a
  // junction's mouth, a cross-cut, a stray), and inside it and still be rock: deeper are objects
  // in the roadway (equipment, the conveyor, people), left out of the measured outline. 0.5 m
  // of rock left standing would stop the roadheader's own cutting head.
  double max_overbreak = 1.0;
  double max_underbreak = 0.5;
  // The survey's tolerance band, metres: the summary lists the runs of sections whose over- or
  // under-break exceeds it (5 cm: a roadheader's cutting accuracy and the map's own noise).
  double tolerance = 0.05;
  // Profile chainage range (metres); the cloud's extent along the midline where these are equal.
  double from = 0.0, to = 0.0;

  bool IsValid(std::string* why) const;
};

template <typename Io>
void Fields(Io& io, ProfileOptions& o) {
  io.Section("profile");
  io.Field("every", o.every);
  io.Field("slice", o.slice);
  io.Field("bin", o.bin);
  io.Field("min_bin_points", o.min_bin_points);
  io.Field("layer_gap", o.layer_gap);
  io.Field("fixture_width", o.fixture_width);
  io.Field("neighbour_radius", o.neighbour_radius);
  io.Field("min_neighbours", o.min_neighbours);
  io.Field("max_face_angle", o.max_face_angle);
  io.Field("max_overbreak", o.max_overbreak);
  io.Field("max_underbreak", o.max_underbreak);
  io.Field("tolerance", o.tolerance);
  io.Field("from", o.from);
  io.Field("to", o.to);
  io.EndSection();
}

// Where on the outline a maximum lies.
struct OutlinePlace {
  OutlinePart part = OutlinePart::kFloor;
  double angle_deg = 0.0;  // DesignOutline::AngleAt
  double along = 0.0;      // metres of outline
};

struct SectionPoint {
  float across = 0, up = 0;  // metres, section coordinates
  float distance = 0;        // signed, metres
  bool kept = false;         // counted in the measured outline (not a stray, not an object)
};

struct Section {
  double chainage = 0.0;                               // profile chainage, metres
  double design_area = 0.0, measured_area = 0.0;       // square metres
  double overbreak_area = 0.0, underbreak_area = 0.0;  // square metres, observed bins
  double max_overbreak = 0.0, max_underbreak = 0.0;    // metres, both >= 0
  OutlinePlace max_overbreak_at, max_underbreak_at;
  double coverage = 0.0;  // share of the outline's length observed, [0, 1]
  // The measured centre's offset from the design's: horizontal (metres, > 0 right) from the two
  // walls, vertical (> 0 up) from the roof and the floor; NaN where either side is unobserved.
  double centre_offset_across = 0.0, centre_offset_up = 0.0;
  std::size_t points = 0, points_kept = 0;
  std::vector<double> bin_distance;   // per bin, metres; NaN where unobserved
  std::vector<SectionPoint> samples;  // the slice's points
};

struct ProfileSummary {
  std::size_t sections = 0, points = 0;
  double overbreak_volume = 0.0, underbreak_volume = 0.0;  // cubic metres, between sections
  double design_volume = 0.0;                              // cubic metres over the same span
  double mean_coverage = 0.0;
  double seconds = 0.0;
};

struct ProfileResult {
  std::vector<Section> sections;  // by chainage
  ProfileSummary summary;
  double origin_chainage = 0.0;  // design chainage of the profile chainage 0
};

// `points`: the map (metres, map frame); `origin`: the point whose projection on the midline is
// profile chainage 0 (the first body pose; the map origin). `deviation`, when given, gets each
// point's signed distance to the design surface (metres; the section through the point; NaN for
// a point that is not finite), for a deviation colouring.
ProfileResult ComputeProfiles(const std::vector<Eigen::Vector3f>& points,
                              const core::RoadwayDesign& design, const Eigen::Vector3d& origin,
                              const ProfileOptions& options,
                              std::vector<float>* deviation = nullptr);

// A colour for a signed distance (metres): blue under-break, green on the design, red
// over-break, saturated at ±`scale`; grey beyond ±`limit` (objects, strays). RGB.
Eigen::Matrix<std::uint8_t, 3, 1> DeviationColour(double distance, double scale, double limit);

}  // namespace headway::survey
