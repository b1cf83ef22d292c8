#include "headway/sim/floor_plan.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "headway/core/options.hpp"
#include "headway/core/pose.hpp"

namespace headway::sim {
namespace {

// An axis-aligned free box, metres.
struct Box {
  double x0, y0, x1, y1;
};

// A corridor of width w along the segment a -> b (axis-aligned), its ends extended by w / 2 so
// that corridors meeting at a corner join.
Box Corridor(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double w) {
  const double h = 0.5 * w;
  return {std::min(a.x(), b.x()) - h, std::min(a.y(), b.y()) - h, std::max(a.x(), b.x()) + h,
          std::max(a.y(), b.y()) + h};
}

// Niches along the segment a -> b (axis-aligned) of a corridor of width w, alternating sides
// unless `side` is +1 or -1 (left or right of a -> b only), at spacings drawn from `rng`; the
// same draws give the same places on two parallel segments.
void AddNiches(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double w,
               const FloorPlanOptions& o, std::mt19937_64& rng, int side, std::vector<Box>& out) {
  std::uniform_real_distribution<double> spacing(o.niche_spacing_min, o.niche_spacing_max);
  const double length = (b - a).norm();
  const Eigen::Vector2d along = (b - a) / length, left(-along.y(), along.x());
  int next_side = 1;
  for (double s = spacing(rng); s < length - o.niche_width; s += spacing(rng)) {
    const int sd = side != 0 ? side : next_side;
    next_side = -next_side;
    const Eigen::Vector2d c = a + s * along;
    const Eigen::Vector2d p = c - 0.5 * o.niche_width * along + sd * 0.5 * w * left;
    const Eigen::Vector2d q =
        c + 0.5 * o.niche_width * along + sd * (0.5 * w + o.niche_depth) * left;
    out.push_back({std::min(p.x(), q.x()), std::min(p.y(), q.y()), std::max(p.x(), q.x()),
                   std::max(p.y(), q.y())});
  }
}

// Poses along waypoints: straight at `step`, turning on the spot at `turn_step` where the
// heading changes; stamps at `speed` (turns at 0.5 rad/s).
core::Trajectory Drive(const std::vector<Eigen::Vector2d>& waypoints, const FloorPlanOptions& o) {
  constexpr double kTurnRate = 0.5;  // radians per second
  core::Trajectory path;
  double t = 0.0, heading = 0.0;
  bool first = true;
  auto add = [&](const Eigen::Vector2d& p, double th) {
    path.Add(t, core::Pose2(p.x(), p.y(), th).ToPose3());
  };
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Eigen::Vector2d a = waypoints[i], b = waypoints[i + 1];
    const double length = (b - a).norm();
    if (length <= 0.0) continue;
    const double target = std::atan2(b.y() - a.y(), b.x() - a.x());
    if (first) {
      heading = target;
      add(a, heading);
      first = false;
    }
    const double turn = core::NormalizeAngle(target - heading);
    const int turns = static_cast<int>(std::ceil(std::abs(turn) / o.turn_step - 1e-9));
    for (int k = 1; k <= turns; ++k) {
      t += std::abs(turn) / turns / kTurnRate;
      add(a, heading + turn * k / turns);
    }
    heading = target;
    const int steps = std::max(1, static_cast<int>(std::ceil(length / o.step - 1e-9)));
    for (int k = 1; k <= steps; ++k) {
      t += length / steps / o.speed;
      add(a + (b - a) * (static_cast<double>(k) / steps), heading);
    }
  }
  return path;
}

}  // namespace

std::vector<std::string> FloorPlanLayouts() { return {"corridor", "ring", "branches"}; }

FloorPlanOptions FloorPlanPreset(const std::string& layout) {
  FloorPlanOptions o;
  o.layout = layout;
  if (layout == "corridor") return o;
  if (layout == "ring" || layout == "branches") {
    o.length = 60.0;
    o.passes = 2;
    return o;
  }
  throw std::invalid_argument("floor plan: no layout " + layout + " (corridor, ring, branches)");
}

bool FloorPlanOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* what) {
    if (why) *why = std::string("floor_plan: ") + what;
    return false;
  };
  const auto layouts = FloorPlanLayouts();
  if (std::find(layouts.begin(), layouts.end(), layout) == layouts.end()) {
    return fail("layout must be corridor, ring or branches");
  }
  if (!(width >= 1.0 && width <= 20.0)) return fail("width must be in [1, 20] m");
  if (!(length >= 4.0 * width && length <= 2000.0))
    return fail("length must be in [4 width, 2000] m");
  if (!(niche_spacing_min > niche_width && niche_spacing_max >= niche_spacing_min)) {
    return fail("niche spacings must exceed niche_width, max >= min");
  }
  if (!(niche_width > 0.0 && niche_depth > 0.0)) return fail("niche sizes must be > 0");
  if (passes < 1 || passes > 100) return fail("passes must be in [1, 100]");
  if (!(step > 0.0 && step <= 5.0 && turn_step > 0.0 && turn_step <= 1.0 && speed > 0.0)) {
    return fail("step must be in (0, 5] m, turn_step in (0, 1] rad, speed > 0");
  }
  if (!(resolution >= 0.01 && resolution <= 0.5))
    return fail("resolution must be in [0.01, 0.5] m");
  return true;
}

FloorPlan MakeFloorPlan(const FloorPlanOptions& o) {
  core::RequireValid(o);
  std::mt19937_64 rng(o.seed);
  std::vector<Box> free;
  std::vector<Eigen::Vector2d> lap;  // waypoints of one lap (or one there-and-back)
  const double L = o.length, w = o.width, end = 1.5;  // end: metres kept from a dead end
  using V = Eigen::Vector2d;
  if (o.layout == "corridor") {
    free.push_back(Corridor(V(0, 0), V(L, 0), w));
    AddNiches(V(0, 0), V(L, 0), w, o, rng, 0, free);
    lap = {V(end, 0), V(L - end, 0), V(end, 0)};
  } else if (o.layout == "ring") {
    const std::vector<V> corners{V(0, 0), V(L, 0), V(L, L), V(0, L), V(0, 0)};
    for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
      free.push_back(Corridor(corners[i], corners[i + 1], w));
      AddNiches(corners[i], corners[i + 1], w, o, rng, 0, free);
    }
    lap = {V(w, 0), V(L, 0), V(L, L), V(0, L), V(0, 0), V(w, 0)};
  } else {  // branches: trunk, two identical branches (their niches at the same places), trunk
    const double s = 0.5 * w + 1.0;  // branch centres this far either side: 2 m of rock between
    const double a = 20.0, b = 20.0 + L;
    free.push_back(Corridor(V(0, 0), V(a, 0), w));
    free.push_back(Corridor(V(a, -s), V(a, s), w));
    free.push_back(Corridor(V(b, -s), V(b, s), w));
    free.push_back(Corridor(V(b, 0), V(b + 20.0, 0), w));
    const std::mt19937_64 branch_rng = rng;
    std::mt19937_64 top = branch_rng, bottom = branch_rng;
    free.push_back(Corridor(V(a, s), V(b, s), w));
    AddNiches(V(a, s), V(b, s), w, o, top, 1, free);
    free.push_back(Corridor(V(a, -s), V(b, -s), w));
    AddNiches(V(a, -s), V(b, -s), w, o, bottom, -1, free);
    lap = {V(end, 0), V(a, 0),  V(a, s),  V(b, s), V(b, 0),  V(b + 20.0 - end, 0),
           V(b, 0),   V(b, -s), V(a, -s), V(a, 0), V(end, 0)};
  }
  std::vector<V> waypoints;
  for (int p = 0; p < o.passes; ++p) {
    waypoints.insert(waypoints.end(), lap.begin() + (p == 0 ? 0 : 1), lap.end());
  }

  V lo = V::Constant(1e300), hi = -lo;
  for (const Box& b : free) {
    lo = lo.cwiseMin(V(b.x0, b.y0));
    hi = hi.cwiseMax(V(b.x1, b.y1));
  }
  const double margin = 1.0;  // metres of rock around everything
  lo -= V::Constant(margin);
  hi += V::Constant(margin);
  const int width = static_cast<int>(std::ceil((hi.x() - lo.x()) / o.resolution));
  const int height = static_cast<int>(std::ceil((hi.y() - lo.y()) / o.resolution));
  FloorPlan plan;
  plan.map = core::OccupancyGrid(width, height, o.resolution, lo, 100);
  for (const Box& b : free) {
    const int x0 = static_cast<int>(std::lround((b.x0 - lo.x()) / o.resolution));
    const int x1 = static_cast<int>(std::lround((b.x1 - lo.x()) / o.resolution));
    const int y0 = static_cast<int>(std::lround((b.y0 - lo.y()) / o.resolution));
    const int y1 = static_cast<int>(std::lround((b.y1 - lo.y()) / o.resolution));
    for (int y = std::max(0, y0); y < std::min(height, y1); ++y) {
      for (int x = std::max(0, x0); x < std::min(width, x1); ++x) plan.map.at(x, y) = 0;
    }
  }
  plan.path = Drive(waypoints, o);
  return plan;
}

}  // namespace headway::sim
