#pragma once
// Everything `headway simulate` can vary, with its defaults (the `roadway` preset). Units are
// metres, seconds, degrees and metres per second unless a name says otherwise; positions of the
// sensors are in the body frame (X right, Y forward, Z up; origin on the floor at the machine's
// centre).

#include <cstdint>
#include <string>
#include <vector>

#include "headway/core/options.hpp"

namespace headway::sim {

// A stretch of roadway cut beyond (over-break) or short of (under-break) the design section on
// one side: chainage from/to in metres from the machine's start (the map origin's projection,
// as `headway profile` counts it), side one of left, right, roof, floor, and depth in metres
// along the side's outward normal (> 0 over-break, < 0 under-break). The rendered depth, the
// laser and the true surface follow the cut; roadway.yaml keeps the design.
struct BreakSegment {
  double from = 0.0, to = 0.0;
  std::string side = "left";
  double depth = 0.0;
};

template <typename Io>
void Fields(Io& io, BreakSegment& b) {
  io.Field("from", b.from);
  io.Field("to", b.to);
  io.Field("side", b.side);
  io.Field("depth", b.depth);
}

struct RoadwayOptions {
  std::string shape = "rectangle";  // rectangle | arch
  double width = 4.5;
  double height = 3.5;
  double arch_radius = 2.25;   // roof radius of an arch section (>= width / 2)
  double drive_length = 60.0;  // how far the machine advances from its start
  double behind = 10.0;        // roadway behind the start position
  double face_margin = 6.0;    // from the furthest body position to the face
  double curve_start = 20.0;   // chainage from the start where a curve begins
  double curve_length = 25.0;
  double curve_radius = 150.0;  // > 0 turns left, < 0 right, 0 = no curve
  double grade_pct = 3.0;       // rise of the floor along the roadway, percent
  double mesh_step = 0.5;       // triangle size of the walls
  bool junction = false;        // a T junction branching to the left
  double junction_chainage = 6.0;
  double junction_width = 4.0;
  double junction_length = 12.0;
  double bolt_spacing = 1.0;            // roof bolts along and across
  bool conveyor = true;                 // belt conveyor on the right
  bool cable_tray = true;               // cable tray on the left wall
  int equipment = 3;                    // boxes of equipment on the left side of the floor
  int rocks = 12;                       // loose rocks along the walls
  std::vector<BreakSegment> overbreak;  // cut deviations from the design section (none)
};

struct MotionOptions {
  double speed = 0.3;            // advancing and reversing speed
  double ramp = 1.0;             // seconds to reach full speed
  double weave_amplitude = 0.1;  // lateral weaving: 0 to 2x this to the right
  double weave_wavelength = 12.0;
  double yaw_amplitude = 0.8;    // degrees of yaw oscillation on top of the path heading
  double pitch_amplitude = 0.5;  // degrees
  double roll_amplitude = 1.0;   // degrees
  // Times faster the yaw, pitch and roll oscillations go than a roadheader's slow sway (periods
  // 9, 6.5 and 11 s at 1). At 3, a yaw amplitude of 25 degrees sweeps 52 degrees/s at the peak
  // (a 3 s period), as a hand-held camera turns in TUM's fr1 sequences. At most 20 (a 0.45 s
  // yaw period, faster than any hand sweeps a camera).
  double oscillation_speedup = 1.0;
  std::vector<double> cut_stops{30.0, 60.0};  // chainages from the start where it stops to cut
  double cut_duration = 20.0;                 // seconds per stop
  double cut_yaw = 3.0;                       // degrees of body yaw while the boom sweeps
  double start_time = 1000.0;                 // stamp of the first frame
};

struct CameraOptions {
  double rate = 15.0;                    // frames per second
  std::string intrinsics = "freiburg1";  // TUM preset (with its distortion) for the images
  int width = 640;
  int height = 480;
  std::vector<double> position{0.0, 2.0, 2.1};  // body frame
  double tilt = -8.0;                           // degrees of pitch (negative looks down)
  double min_depth = 0.4;                       // no reading closer
  double max_depth = 8.0;                       // no reading further
  double depth_noise = 1.4e-3;                  // sigma = depth_noise * z^2 (metres)
  double dropout = 0.01;                        // fraction of readings lost at random
  double grazing = 80.0;  // degrees between ray and normal beyond which depth is lost
};

struct LaserOptions {
  double rate = 20.0;
  double fov = 270.0;       // degrees, centred on the forward direction
  double resolution = 0.5;  // degrees between beams
  double max_range = 30.0;
  double min_range = 0.05;
  double noise = 0.01;                          // sigma, metres
  std::vector<double> position{0.0, 4.2, 0.9};  // body frame, scanning level
};

struct LightingOptions {
  double lamp_power = 6.0;  // relative irradiance of each of the two lamps at 1 m
  double ambient = 0.02;
  double exposure = 1.0;
  double dust = 0.0;   // extinction per metre (contrast loss)
  double noise = 1.5;  // sensor noise sigma, 8-bit grey levels
};

struct OdometryOptions {
  double scale_error = 0.03;         // track slip: distance over-read by this fraction
  double yaw_drift = 0.3;            // degrees of heading error per metre travelled
  double translation_noise = 0.002;  // metres per frame, white
  double yaw_noise = 0.05;           // degrees per frame, white
};

struct SimOptions {
  RoadwayOptions roadway;
  MotionOptions motion;
  CameraOptions camera;
  LaserOptions laser;
  LightingOptions lighting;
  OdometryOptions odometry;
  std::uint64_t seed = 1;
  int threads = 0;  // 0 = all cores

  bool IsValid(std::string* why) const;
};

// Presets: roadway (the defaults), small, dark, junction. Throws std::invalid_argument for an
// unknown name.
SimOptions Preset(const std::string& name);
std::vector<std::string> PresetNames();

// Names every option once, for loading (io::ConfigReader) and dumping (io::ConfigWriter).
template <typename Io, typename Options>
void Fields(Io& io, Options& o) {
  io.Section("roadway");
  io.Field("shape", o.roadway.shape);
  io.Field("width", o.roadway.width);
  io.Field("height", o.roadway.height);
  io.Field("arch_radius", o.roadway.arch_radius);
  io.Field("drive_length", o.roadway.drive_length);
  io.Field("behind", o.roadway.behind);
  io.Field("face_margin", o.roadway.face_margin);
  io.Field("curve_start", o.roadway.curve_start);
  io.Field("curve_length", o.roadway.curve_length);
  io.Field("curve_radius", o.roadway.curve_radius);
  io.Field("grade_pct", o.roadway.grade_pct);
  io.Field("mesh_step", o.roadway.mesh_step);
  io.Field("junction", o.roadway.junction);
  io.Field("junction_chainage", o.roadway.junction_chainage);
  io.Field("junction_width", o.roadway.junction_width);
  io.Field("junction_length", o.roadway.junction_length);
  io.Field("bolt_spacing", o.roadway.bolt_spacing);
  io.Field("conveyor", o.roadway.conveyor);
  io.Field("cable_tray", o.roadway.cable_tray);
  io.Field("equipment", o.roadway.equipment);
  io.Field("rocks", o.roadway.rocks);
  core::ListField(io, "overbreak", o.roadway.overbreak);
  io.EndSection();
  io.Section("motion");
  io.Field("speed", o.motion.speed);
  io.Field("ramp", o.motion.ramp);
  io.Field("weave_amplitude", o.motion.weave_amplitude);
  io.Field("weave_wavelength", o.motion.weave_wavelength);
  io.Field("yaw_amplitude", o.motion.yaw_amplitude);
  io.Field("pitch_amplitude", o.motion.pitch_amplitude);
  io.Field("roll_amplitude", o.motion.roll_amplitude);
  io.Field("oscillation_speedup", o.motion.oscillation_speedup);
  io.Field("cut_stops", o.motion.cut_stops);
  io.Field("cut_duration", o.motion.cut_duration);
  io.Field("cut_yaw", o.motion.cut_yaw);
  io.Field("start_time", o.motion.start_time);
  io.EndSection();
  io.Section("camera");
  io.Field("rate", o.camera.rate);
  io.Field("intrinsics", o.camera.intrinsics);
  io.Field("width", o.camera.width);
  io.Field("height", o.camera.height);
  io.Field("position", o.camera.position);
  io.Field("tilt", o.camera.tilt);
  io.Field("min_depth", o.camera.min_depth);
  io.Field("max_depth", o.camera.max_depth);
  io.Field("depth_noise", o.camera.depth_noise);
  io.Field("dropout", o.camera.dropout);
  io.Field("grazing", o.camera.grazing);
  io.EndSection();
  io.Section("laser");
  io.Field("rate", o.laser.rate);
  io.Field("fov", o.laser.fov);
  io.Field("resolution", o.laser.resolution);
  io.Field("max_range", o.laser.max_range);
  io.Field("min_range", o.laser.min_range);
  io.Field("noise", o.laser.noise);
  io.Field("position", o.laser.position);
  io.EndSection();
  io.Section("lighting");
  io.Field("lamp_power", o.lighting.lamp_power);
  io.Field("ambient", o.lighting.ambient);
  io.Field("exposure", o.lighting.exposure);
  io.Field("dust", o.lighting.dust);
  io.Field("noise", o.lighting.noise);
  io.EndSection();
  io.Section("odometry");
  io.Field("scale_error", o.odometry.scale_error);
  io.Field("yaw_drift", o.odometry.yaw_drift);
  io.Field("translation_noise", o.odometry.translation_noise);
  io.Field("yaw_noise", o.odometry.yaw_noise);
  io.EndSection();
  io.Field("seed", o.seed);
  io.Field("threads", o.threads);
}

}  // namespace headway::sim
