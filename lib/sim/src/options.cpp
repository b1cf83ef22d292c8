#include "headway/sim/options.hpp"

#include <cmath>
#include <stdexcept>

#include "headway/core/camera.hpp"

namespace headway::sim {

bool SimOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  const auto& r = roadway;
  if (r.shape != "rectangle" && r.shape != "arch") return fail("roadway.shape: rectangle or arch");
  if (!(r.width > 2.7 && r.height > 2.5)) return fail("roadway: width > 2.7 m, height > 2.5 m");
  if (r.shape == "arch" && r.arch_radius < r.width / 2.0) {
    return fail("roadway.arch_radius must be at least width / 2");
  }
  if (!(r.drive_length > 0 && r.behind >= 2 && r.face_margin >= 5.0)) {
    return fail(
        "roadway: drive_length > 0, behind >= 2 m, face_margin >= 5 m (clear of the "
        "machine's front)");
  }
  if (!(r.mesh_step >= 0.05 && r.mesh_step <= 2.0)) return fail("roadway.mesh_step in [0.05, 2]");
  if (r.curve_radius != 0.0 && std::abs(r.curve_radius) < 20.0) {
    return fail("roadway.curve_radius: 0 or at least 20 m");
  }
  if (!(r.bolt_spacing >= 0.3)) return fail("roadway.bolt_spacing >= 0.3 m");
  if (r.junction && r.shape != "rectangle") return fail("a junction needs a rectangular section");
  if (r.junction && !(r.junction_width > 2.0 && r.junction_length > r.width)) {
    return fail("roadway.junction_width > 2 m and junction_length > width");
  }
  if (r.equipment < 0 || r.rocks < 0) return fail("roadway.equipment and rocks >= 0");
  for (const BreakSegment& b : r.overbreak) {
    if (b.side != "left" && b.side != "right" && b.side != "roof" && b.side != "floor") {
      return fail("roadway.overbreak: side is left, right, roof or floor (not '" + b.side + "')");
    }
    if (!(b.to > b.from)) return fail("roadway.overbreak: to must exceed from");
    // Over-break up to a metre, under-break up to half a metre (rock left standing that the
    // machine, 2.5 m wide and 2.2 m high here, still passes in a 4.5 x 3.5 m section).
    if (!(std::abs(b.depth) <= 1.0) || !(b.depth > -0.5)) {
      return fail("roadway.overbreak: depth in (-0.5, 1] m");
    }
  }
  const auto& m = motion;
  if (!(m.speed >= 0.05 && m.speed <= 2.0)) return fail("motion.speed in [0.05, 2] m/s");
  if (!(m.ramp > 0 && m.weave_wavelength > 0 && m.cut_duration >= 0)) {
    return fail("motion: ramp > 0, weave_wavelength > 0, cut_duration >= 0");
  }
  if (!(m.oscillation_speedup > 0 && m.oscillation_speedup <= 20)) {
    return fail("motion.oscillation_speedup in (0, 20]");
  }
  const auto& c = camera;
  if (!(c.rate > 0 && c.rate <= 100)) return fail("camera.rate in (0, 100] Hz");
  if (!core::TumPresetFromName(c.intrinsics)) {
    return fail("camera.intrinsics: freiburg1, freiburg2 or freiburg3");
  }
  if (c.width < 16 || c.height < 16 || c.width > 4096 || c.height > 4096) {
    return fail("camera.width/height in [16, 4096]");
  }
  if (c.position.size() != 3 || laser.position.size() != 3) {
    return fail("camera.position and laser.position are [x, y, z]");
  }
  if (!(c.min_depth > 0 && c.max_depth > c.min_depth && c.depth_noise >= 0 && c.dropout >= 0 &&
        c.dropout < 1)) {
    return fail("camera: 0 < min_depth < max_depth, depth_noise >= 0, dropout in [0, 1)");
  }
  const auto& l = laser;
  if (!(l.rate > 0 && l.fov > 0 && l.fov <= 360 && l.resolution > 0.01 && l.max_range > 0 &&
        l.noise >= 0)) {
    return fail("laser: rate > 0, fov in (0, 360], resolution > 0.01, max_range > 0, noise >= 0");
  }
  if (!(lighting.lamp_power >= 0 && lighting.ambient >= 0 && lighting.dust >= 0 &&
        lighting.noise >= 0 && lighting.exposure > 0)) {
    return fail("lighting: values must not be negative");
  }
  if (threads < 0) return fail("threads >= 0");
  return true;
}

std::vector<std::string> PresetNames() { return {"roadway", "small", "dark", "junction"}; }

SimOptions Preset(const std::string& name) {
  SimOptions o;
  if (name == "roadway") return o;
  auto small = [](SimOptions& s) {
    s.roadway.drive_length = 5.0;
    s.roadway.behind = 6.0;
    s.roadway.curve_start = 1.0;
    s.roadway.curve_length = 8.0;
    s.roadway.curve_radius = 80.0;
    s.roadway.grade_pct = 2.0;
    s.roadway.equipment = 1;
    s.roadway.rocks = 6;
    s.motion.cut_stops.clear();
    s.motion.ramp = 0.5;
    s.camera.rate = 10.0;
    s.laser.rate = 10.0;
  };
  if (name == "small") {
    small(o);
    return o;
  }
  if (name == "dark") {
    small(o);
    o.lighting.lamp_power = 1.5;
    o.lighting.ambient = 0.004;
    o.lighting.dust = 0.12;
    o.lighting.noise = 5.0;
    return o;
  }
  if (name == "junction") {
    small(o);
    o.roadway.drive_length = 14.0;
    o.roadway.curve_radius = 0.0;
    o.roadway.grade_pct = 1.0;
    o.roadway.junction = true;
    o.roadway.junction_chainage = 7.0;
    o.roadway.mesh_step = 0.25;
    o.roadway.equipment = 2;
    return o;
  }
  throw std::invalid_argument("unknown preset '" + name + "' (roadway, small, dark, junction)");
}

}  // namespace headway::sim
