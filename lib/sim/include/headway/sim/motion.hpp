#pragma once
// The simulated roadway's midline and the roadheader's motion along it.

#include <Eigen/Core>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/roadway.hpp"
#include "headway/sim/options.hpp"

namespace headway::sim {

// The designed midline as a smooth curve of chainage s (metres from the roadway's start, which
// lies `behind` metres behind the machine's start): straight, then an arc, then straight, with a
// constant grade. Map frame: the machine starts at the origin heading +Y, so the midline passes
// through the origin with heading 0 at s = behind.
class Midline {
 public:
  explicit Midline(const RoadwayOptions& options);

  double start_chainage() const { return start_; }  // chainage of the machine's start
  double face_chainage() const { return face_; }    // chainage of the cutting face
  double Heading(double s) const;                   // radians, body-yaw convention
  double Grade() const { return grade_; }           // radians
  Eigen::Vector3d Point(double s) const;            // floor centre, map frame
  Eigen::Vector3d Forward(double s) const;          // horizontal unit tangent
  Eigen::Vector3d Right(double s) const;            // horizontal unit normal to the right

  // The design file's polyline, a point every `step` metres from 0 to the face.
  core::RoadwayDesign Design(const RoadwayOptions& options, double step = 0.5) const;

 private:
  double start_, face_, grade_;
  double curve_begin_, curve_end_, curvature_;
  double step_ = 0.05;
  std::vector<Eigen::Vector2d> xy_;  // integrated plan positions from chainage 0, every step_
};

// The machine advances from its start to drive_length, stopping to cut at each cut stop (holding
// still while yawing as the boom sweeps), then reverses to the start.
class MotionPlan {
 public:
  MotionPlan(const Midline& midline, const MotionOptions& options, double drive_length);

  double Duration() const { return duration_; }  // seconds
  double ChainageAt(double t) const;             // of the body origin
  // T_map_body at time t (seconds from the start, clamped to [0, Duration]).
  core::Pose3 BodyAt(double t) const;

 private:
  struct Phase {
    double t0, t1;  // seconds
    double s0, s1;  // chainages; equal for a stop
  };
  double PhaseChainage(const Phase& p, double t) const;

  const Midline& midline_;
  MotionOptions options_;
  std::vector<Phase> phases_;
  double duration_ = 0.0;
};

}  // namespace headway::sim
