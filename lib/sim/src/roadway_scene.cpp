#include "roadway_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace headway::sim::internal {
namespace {

using Vec = Eigen::Vector3d;

struct ProfilePoint {
  double x, z;        // lateral (right) and height, metres
  Material material;  // of the piece from this point to the next
};

// The closed cross-section as a polyline: floor (left to right), right wall, roof, left wall;
// pieces no longer than `step`.
std::vector<ProfilePoint> Profile(const RoadwayOptions& o, double step) {
  std::vector<ProfilePoint> pts;
  const double hw = o.width / 2.0;
  auto line = [&](double x0, double z0, double x1, double z1, Material m) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(x1 - x0, z1 - z0) / step)));
    for (int i = 0; i < n; ++i) {
      const double f = static_cast<double>(i) / n;
      pts.push_back({x0 + f * (x1 - x0), z0 + f * (z1 - z0), m});
    }
  };
  if (o.shape == "arch") {
    const double r = std::max(o.arch_radius, hw);
    const double cz = o.height - r;                       // centre height of the roof arc
    const double wall = cz + std::sqrt(r * r - hw * hw);  // wall top
    line(-hw, 0, hw, 0, Material::kFloor);
    line(hw, 0, hw, wall, Material::kRock);
    const double a0 = std::atan2(wall - cz, hw), a1 = M_PI - a0;
    const int n = std::max(2, static_cast<int>(std::ceil(r * (a1 - a0) / step)));
    for (int i = 0; i < n; ++i) {
      const double a = a0 + (a1 - a0) * i / n;
      pts.push_back({r * std::cos(a), cz + r * std::sin(a), Material::kRoofMesh});
    }
    line(-hw, wall, -hw, 0, Material::kRock);
  } else {
    line(-hw, 0, hw, 0, Material::kFloor);
    line(hw, 0, hw, o.height, Material::kRock);
    line(hw, o.height, -hw, o.height, Material::kRoofMesh);
    line(-hw, o.height, -hw, 0, Material::kRock);
  }
  return pts;
}

double RoofHeight(const RoadwayOptions& o, double x) {
  if (o.shape != "arch") return o.height;
  const double r = std::max(o.arch_radius, o.width / 2.0);
  const double cz = o.height - r;
  return cz + std::sqrt(std::max(0.0, r * r - x * x));
}

class Builder {
 public:
  explicit Builder(std::vector<Triangle>& out) : out_(out) {}

  void Tri(const Vec& a, const Vec& b, const Vec& c, Material m) {
    out_.push_back({a.cast<float>(), b.cast<float>(), c.cast<float>(), m});
  }
  void Quad(const Vec& a, const Vec& b, const Vec& c, const Vec& d, Material m) {
    Tri(a, b, c, m);
    Tri(a, c, d, m);
  }
  // An oriented box: centre, unit axes, half sizes.
  void Box(const Vec& c, const Vec& ex, const Vec& ey, const Vec& ez, const Vec& h, Material m) {
    Vec v[8];
    for (int i = 0; i < 8; ++i) {
      v[i] = c + ((i & 1) ? 1 : -1) * h.x() * ex + ((i & 2) ? 1 : -1) * h.y() * ey +
             ((i & 4) ? 1 : -1) * h.z() * ez;
    }
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) Quad(v[f[0]], v[f[1]], v[f[2]], v[f[3]], m);
  }

 private:
  std::vector<Triangle>& out_;
};

// A straight or curved tunnel swept along `frame(s)` for s in [s0, s1], a ring every `step` and
// one `kEdge` either side of each chainage in `edges`; `shape(s, point)` gives the profile point's
// (x, z) at chainage s; `keep` decides per quad (by its four corners) whether it is built.
template <typename Frame, typename Shape, typename Keep>
void Sweep(Builder& b, const std::vector<ProfilePoint>& profile, double s0, double s1, double step,
           const std::vector<double>& edges, Frame frame, Shape shape, Keep keep) {
  constexpr double kEdge = 0.005;  // metres: a cut's end is a step 1 cm long
  const int uniform = std::max(1, static_cast<int>(std::ceil((s1 - s0) / step)));
  std::vector<double> rings;
  for (int k = 0; k <= uniform; ++k) rings.push_back(s0 + (s1 - s0) * k / uniform);
  for (double e : edges) {
    for (double s : {e - kEdge, e + kEdge}) {
      if (s > s0 && s < s1) rings.push_back(s);
    }
  }
  std::sort(rings.begin(), rings.end());
  rings.erase(std::unique(rings.begin(), rings.end(),
                          [](double a, double c) { return std::abs(a - c) < 1e-6; }),
              rings.end());
  std::vector<Vec> prev, curr;
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const double s = rings[k];
    Vec origin, right, up;
    frame(s, origin, right, up);
    curr.clear();
    for (const auto& p : profile) {
      const Eigen::Vector2d xz = shape(s, p);
      curr.push_back(origin + xz.x() * right + xz.y() * up);
    }
    if (k > 0) {
      const std::size_t n = curr.size();
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t jn = (j + 1) % n;
        const Vec q[4] = {prev[j], prev[jn], curr[jn], curr[j]};
        if (keep(q)) b.Quad(q[0], q[1], q[2], q[3], profile[j].material);
      }
    }
    std::swap(prev, curr);
  }
}

// The profile point moved by the cuts in force at chainage s (sim chainage, from the roadway's
// back end): a side's points, corners included, along its outward normal (the arch's roof
// radially from the arc's centre).
class Cuts {
 public:
  Cuts(const RoadwayOptions& o, double start_chainage) : o_(o), start_(start_chainage) {}

  std::vector<double> Edges() const {
    std::vector<double> e;
    for (const BreakSegment& b : o_.overbreak) {
      e.push_back(start_ + b.from);
      e.push_back(start_ + b.to);
    }
    return e;
  }

  // The depth cut at chainage s on `side` (metres, > 0 over-break), for what is fixed to it.
  double Depth(double s, const std::string& side) const {
    double d = 0.0;
    for (const BreakSegment& b : o_.overbreak) {
      if (b.side == side && s >= start_ + b.from && s <= start_ + b.to) d += b.depth;
    }
    return d;
  }

  Eigen::Vector2d operator()(double s, const ProfilePoint& p) const {
    Eigen::Vector2d xz(p.x, p.z);
    constexpr double kOn = 1e-6;  // metres: a point on a side's line
    const double hw = o_.width / 2.0;
    for (const BreakSegment& b : o_.overbreak) {
      if (s < start_ + b.from || s > start_ + b.to) continue;
      if (b.side == "left" && std::abs(p.x + hw) < kOn) xz.x() -= b.depth;
      if (b.side == "right" && std::abs(p.x - hw) < kOn) xz.x() += b.depth;
      if (b.side == "floor" && std::abs(p.z) < kOn) xz.y() -= b.depth;
      if (b.side == "roof") {
        if (o_.shape == "arch") {
          if (p.material != Material::kRoofMesh) continue;
          const double r = std::max(o_.arch_radius, hw);
          const Eigen::Vector2d centre(0.0, o_.height - r);
          xz = centre + (xz - centre) * ((r + b.depth) / r);
        } else if (std::abs(p.z - o_.height) < kOn) {
          xz.y() += b.depth;
        }
      }
    }
    return xz;
  }

 private:
  const RoadwayOptions& o_;
  double start_;
};

// A wall closing the section at chainage s (fan from the centroid).
template <typename Frame>
void Cap(Builder& b, const std::vector<ProfilePoint>& profile, double s, Frame frame, Material m) {
  Vec origin, right, up;
  frame(s, origin, right, up);
  Vec centre = Vec::Zero();
  std::vector<Vec> ring;
  for (const auto& p : profile) ring.push_back(origin + p.x * right + p.z * up);
  for (const auto& v : ring) centre += v;
  centre /= static_cast<double>(ring.size());
  for (std::size_t j = 0; j < ring.size(); ++j) {
    b.Tri(centre, ring[j], ring[(j + 1) % ring.size()], m);
  }
}

}  // namespace

std::vector<Triangle> BuildRoadwayTriangles(const Midline& midline, const RoadwayOptions& o,
                                            std::uint64_t seed) {
  std::vector<Triangle> tris;
  Builder b(tris);
  const auto profile = Profile(o, o.mesh_step);
  const Vec up = Vec::UnitZ();
  auto main_frame = [&](double s, Vec& origin, Vec& right, Vec& u) {
    origin = midline.Point(s);
    right = midline.Right(s);
    u = up;
  };
  const double hw = o.width / 2.0;
  const double face = midline.face_chainage();

  // The junction's branch leaves to the left at chainage sj.
  const double sj = midline.start_chainage() + o.junction_chainage;
  const Vec j_origin = midline.Point(sj), j_axis = -midline.Right(sj),
            j_across = midline.Forward(sj);
  auto in_opening = [&](const Vec& p) {
    const Vec d = p - j_origin;
    return o.junction && std::abs(d.dot(j_across)) < o.junction_width / 2.0 &&
           d.dot(j_axis) > hw - 0.05 && p.z() - j_origin.z() < o.height + 0.05;
  };
  const Cuts cuts(o, midline.start_chainage());
  Sweep(b, profile, 0.0, face, o.mesh_step, cuts.Edges(), main_frame, cuts, [&](const Vec* q) {
    // A wall quad goes only where all its corners lie in the branch's opening: no holes.
    return !(in_opening(q[0]) && in_opening(q[1]) && in_opening(q[2]) && in_opening(q[3]));
  });
  Cap(b, profile, face, main_frame, Material::kFace);
  Cap(b, profile, 0.0, main_frame, Material::kEnd);

  if (o.junction) {
    RoadwayOptions branch = o;
    branch.width = o.junction_width;
    const auto branch_profile = Profile(branch, o.mesh_step);
    // Branch frame: forward = j_axis (to the left of the main roadway), right = -j_across,
    // sloped across with the main roadway's grade so that its floor and roof meet the main
    // roadway's without a gap.
    const Vec branch_right = -j_across - std::tan(midline.Grade()) * up;
    auto branch_frame = [&](double a, Vec& origin, Vec& right, Vec& u) {
      origin = j_origin + a * j_axis;
      right = branch_right;
      u = up;
    };
    Sweep(
        b, branch_profile, hw, o.junction_length, o.mesh_step, {}, branch_frame,
        [](double, const ProfilePoint& p) { return Eigen::Vector2d(p.x, p.z); },
        [](const Vec*) { return true; });
    Cap(b, branch_profile, o.junction_length, branch_frame, Material::kRock);
  }

  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto frame_at = [&](double s, Vec& f, Vec& r) {
    f = midline.Forward(s);
    r = midline.Right(s);
  };

  // Roof bolts on a grid under the roof.
  const double bolt_half_across = hw - 0.5;
  for (double s = 0.5; s < face - 0.3; s += o.bolt_spacing) {
    Vec f, r;
    frame_at(s, f, r);
    for (double x = -bolt_half_across; x <= bolt_half_across + 1e-9; x += o.bolt_spacing) {
      const Vec c =
          midline.Point(s) + x * r + (RoofHeight(o, x) + cuts.Depth(s, "roof") - 0.015) * up;
      b.Box(c, r, f, up, Vec(0.075, 0.075, 0.012), Material::kBoltPlate);
    }
  }
  // Cable tray along the left wall, conveyor along the right, in short straight pieces.
  const double piece = 0.5;
  const double tray_z = std::min(2.6, RoofHeight(o, -hw + 0.3) - 0.6);
  const double conveyor_end = std::max(0.0, face - 8.0);
  for (double s = 0.0; s < face - piece / 2; s += piece) {
    const double sm = s + piece / 2;
    Vec f, r;
    frame_at(sm, f, r);
    const Vec m = midline.Point(sm);
    // Fixed to the wall and the floor they stand on, they follow the cuts.
    const double left = cuts.Depth(sm, "left"), floor = cuts.Depth(sm, "floor");
    if (o.cable_tray) {
      const Vec c = m + (-hw - left + 0.17) * r + tray_z * up;
      if (!in_opening(c)) b.Box(c, r, f, up, Vec(0.15, piece / 2 + 0.005, 0.04), Material::kSteel);
    }
    if (o.conveyor && sm < conveyor_end) {
      b.Box(m + (hw - 0.4) * r + (0.22 - floor) * up, r, f, up, Vec(0.32, piece / 2 + 0.005, 0.22),
            Material::kSteel);
      b.Box(m + (hw - 0.4) * r + (0.48 - floor) * up, r, f, up, Vec(0.30, piece / 2 + 0.005, 0.04),
            Material::kBelt);
    }
  }
  // Equipment on the left side of the floor, evenly along the drive, clear of the junction.
  const double drive = o.drive_length;
  for (int i = 0; i < o.equipment; ++i) {
    double s = midline.start_chainage() + drive * (i + 1.0) / (o.equipment + 1.0);
    if (o.junction && std::abs(s - sj) < o.junction_width) s = sj + o.junction_width;
    Vec f, r;
    frame_at(s, f, r);
    const Vec half(0.3 + 0.1 * unit(rng), 0.5 + 0.3 * unit(rng), 0.35 + 0.25 * unit(rng));
    const Vec c = midline.Point(s) + (-hw - cuts.Depth(s, "left") + 0.1 + half.x()) * r +
                  (half.z() - cuts.Depth(s, "floor")) * up;
    b.Box(c, r, f, up, half, Material::kPaint);
  }
  // Loose rocks at the foot of the left wall and before the face.
  for (int i = 0; i < o.rocks; ++i) {
    const double s = 1.0 + unit(rng) * (face - 2.0);
    Vec f, r;
    frame_at(s, f, r);
    const double size = 0.08 + 0.14 * unit(rng);
    const double yaw = unit(rng) * M_PI;
    const Vec ex = std::cos(yaw) * r + std::sin(yaw) * f;
    const Vec ey = -std::sin(yaw) * r + std::cos(yaw) * f;
    const bool near_face = s > face - 3.0;
    const double x =
        near_face ? (unit(rng) - 0.5) * (o.width - 1.0) : -hw - cuts.Depth(s, "left") + 0.15 + size;
    const Vec c = midline.Point(s) + x * r + (size * 0.6 - cuts.Depth(s, "floor")) * up;
    if (!in_opening(c)) b.Box(c, ex, ey, up, Vec(size, size * 0.8, size * 0.6), Material::kRock);
  }
  return tris;
}

}  // namespace headway::sim::internal
