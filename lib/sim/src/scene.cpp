#include "headway/sim/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace headway::sim {
namespace {

constexpr int kBins = 12;
// Barycentric tolerance: rays along a shared edge must not slip between two triangles.
constexpr float kEdge = 1e-5f;
constexpr std::uint32_t kLeafSize = 4;

struct Box {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  void Grow(const Eigen::Vector3f& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Grow(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  float Area() const {
    if (lo.x() > hi.x()) return 0.0f;
    const Eigen::Vector3f d = hi - lo;
    return 2.0f * (d.x() * d.y() + d.y() * d.z() + d.z() * d.x());
  }
};

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5: closest point by Voronoi regions.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

}  // namespace

Scene::Scene(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) { Build(); }

void Scene::Build() {
  normals_.clear();
  prepared_.clear();
  for (std::uint32_t i = 0; i < triangles_.size(); ++i) {
    const auto& t = triangles_[i];
    Eigen::Vector3f n = (t.b - t.a).cross(t.c - t.a);
    normals_.push_back(n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ());
    prepared_.push_back({t.a, t.b - t.a, t.c - t.a, i});
  }
  nodes_.clear();
  nodes_.reserve(2 * triangles_.size() + 1);
  if (prepared_.empty()) return;
  nodes_.emplace_back();
  BuildNode(0, 0, static_cast<std::uint32_t>(prepared_.size()), 0);
}

void Scene::BuildNode(std::uint32_t index, std::uint32_t begin, std::uint32_t end, int depth) {
  Box bounds, centroids;
  auto centroid = [](const Prepared& p) { return p.a + (p.e1 + p.e2) / 3.0f; };
  for (std::uint32_t i = begin; i < end; ++i) {
    const auto& p = prepared_[i];
    bounds.Grow(p.a);
    bounds.Grow(Eigen::Vector3f(p.a + p.e1));
    bounds.Grow(Eigen::Vector3f(p.a + p.e2));
    centroids.Grow(centroid(p));
  }
  // Padded: an axis-aligned wall has a flat box, which float rounding in the slab test could
  // otherwise miss.
  nodes_[index].lo = bounds.lo - Eigen::Vector3f::Constant(1e-4f);
  nodes_[index].hi = bounds.hi + Eigen::Vector3f::Constant(1e-4f);
  const std::uint32_t n = end - begin;
  const Eigen::Vector3f extent = centroids.hi - centroids.lo;
  if (n <= kLeafSize || depth > 60 || extent.maxCoeff() <= 1e-7f) {
    nodes_[index].first = begin;
    nodes_[index].count = n;
    return;
  }
  // Binned surface-area heuristic over all three axes (a roadway is long and thin, and the best
  // first splits often separate floor, walls and roof rather than cut along its length).
  int best_axis = -1, best = 0;
  float best_cost = bounds.Area() * static_cast<float>(n);  // cost of not splitting
  for (int axis = 0; axis < 3; ++axis) {
    if (extent[axis] <= 1e-7f) continue;
    std::array<Box, kBins> bins;
    std::array<std::uint32_t, kBins> counts{};
    const float scale = kBins / extent[axis];
    for (std::uint32_t i = begin; i < end; ++i) {
      const auto& p = prepared_[i];
      const int b =
          std::min(kBins - 1,
                   std::max(0, static_cast<int>((centroid(p)[axis] - centroids.lo[axis]) * scale)));
      ++counts[b];
      bins[b].Grow(p.a);
      bins[b].Grow(Eigen::Vector3f(p.a + p.e1));
      bins[b].Grow(Eigen::Vector3f(p.a + p.e2));
    }
    std::array<float, kBins - 1> left_cost{}, right_cost{};
    Box acc;
    std::uint32_t acc_n = 0;
    for (int b = 0; b < kBins - 1; ++b) {
      acc.Grow(bins[b]);
      acc_n += counts[b];
      left_cost[b] = acc.Area() * static_cast<float>(acc_n);
    }
    acc = Box();
    acc_n = 0;
    for (int b = kBins - 1; b > 0; --b) {
      acc.Grow(bins[b]);
      acc_n += counts[b];
      right_cost[b - 1] = acc.Area() * static_cast<float>(acc_n);
    }
    for (int b = 0; b < kBins - 1; ++b) {
      const float cost = left_cost[b] + right_cost[b];
      if (cost < best_cost) {
        best_cost = cost;
        best = b;
        best_axis = axis;
      }
    }
  }
  if (best_axis < 0) {
    // No split pays off; keep a leaf unless it is large.
    if (n <= 16) {
      nodes_[index].first = begin;
      nodes_[index].count = n;
      return;
    }
    best_axis = 0;
    for (int axis = 1; axis < 3; ++axis) {
      if (extent[axis] > extent[best_axis]) best_axis = axis;
    }
    best = kBins / 2 - 1;
  }
  const int axis = best_axis;
  const float scale = kBins / extent[axis];
  auto bin_of = [&](const Prepared& p) {
    const int b = static_cast<int>((centroid(p)[axis] - centroids.lo[axis]) * scale);
    return std::min(kBins - 1, std::max(0, b));
  };
  auto mid_it = std::partition(prepared_.begin() + begin, prepared_.begin() + end,
                               [&](const Prepared& p) { return bin_of(p) <= best; });
  std::uint32_t mid = static_cast<std::uint32_t>(mid_it - prepared_.begin());
  if (mid == begin || mid == end) mid = begin + n / 2;  // degenerate split: halve
  // The two children are stored side by side: left at `first`, right at `first + 1`.
  const std::uint32_t left = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[index].first = left;
  nodes_[index].count = 0;
  BuildNode(left, begin, mid, depth + 1);
  BuildNode(left + 1, mid, end, depth + 1);
}

std::optional<Hit> Scene::Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                               float max_distance, float min_distance) const {
  if (nodes_.empty()) return std::nullopt;
  // Plain floats in the hot loop: the slab test and Moller-Trumbore on scalars.
  const float ox = origin.x(), oy = origin.y(), oz = origin.z();
  // A zero direction component would make 0 * inf = NaN in the slab test.
  auto nudge = [](float v) { return std::abs(v) < 1e-9f ? std::copysign(1e-9f, v) : v; };
  const float dx = nudge(direction.x()), dy = nudge(direction.y()), dz = nudge(direction.z());
  const float ix = 1.0f / dx, iy = 1.0f / dy, iz = 1.0f / dz;
  const float bx = -ox * ix, by = -oy * iy, bz = -oz * iz;
  float best = max_distance;
  std::uint32_t best_id = 0;
  bool found = false;
  constexpr float kMiss = std::numeric_limits<float>::infinity();
  auto entry_of = [&](const Node& n) {
    float t0 = n.lo.x() * ix + bx, t1 = n.hi.x() * ix + bx;
    float tmin = t0 < t1 ? t0 : t1, tmax = t0 < t1 ? t1 : t0;
    t0 = n.lo.y() * iy + by;
    t1 = n.hi.y() * iy + by;
    tmin = std::max(tmin, t0 < t1 ? t0 : t1);
    tmax = std::min(tmax, t0 < t1 ? t1 : t0);
    t0 = n.lo.z() * iz + bz;
    t1 = n.hi.z() * iz + bz;
    tmin = std::max(tmin, t0 < t1 ? t0 : t1);
    tmax = std::min(tmax, t0 < t1 ? t1 : t0);
    tmin = std::max(tmin, min_distance);
    return (tmin <= tmax && tmin < best) ? tmin : kMiss;
  };
  struct Entry {
    std::uint32_t node;
    float t;
  };
  Entry stack[96];
  int top = 0;
  const float t_root = entry_of(nodes_[0]);
  if (t_root == kMiss) return std::nullopt;
  stack[top++] = {0, t_root};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.t >= best) continue;  // a nearer hit was found after this node was pushed
    const Node& node = nodes_[entry.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Prepared& p = prepared_[i];
        const float e1x = p.e1.x(), e1y = p.e1.y(), e1z = p.e1.z();
        const float e2x = p.e2.x(), e2y = p.e2.y(), e2z = p.e2.z();
        const float px = dy * e2z - dz * e2y, py = dz * e2x - dx * e2z, pz = dx * e2y - dy * e2x;
        const float det = e1x * px + e1y * py + e1z * pz;
        if (det > -1e-12f && det < 1e-12f) continue;
        const float inv_det = 1.0f / det;
        const float tx = ox - p.a.x(), ty = oy - p.a.y(), tz = oz - p.a.z();
        const float u = (tx * px + ty * py + tz * pz) * inv_det;
        if (u < -kEdge || u > 1.0f + kEdge) continue;
        const float qx = ty * e1z - tz * e1y, qy = tz * e1x - tx * e1z, qz = tx * e1y - ty * e1x;
        const float v = (dx * qx + dy * qy + dz * qz) * inv_det;
        if (v < -kEdge || u + v > 1.0f + kEdge) continue;
        const float t = (e2x * qx + e2y * qy + e2z * qz) * inv_det;
        if (t > min_distance && t < best) {
          best = t;
          best_id = p.id;
          found = true;
        }
      }
      continue;
    }
    const std::uint32_t a = node.first, b = node.first + 1;
    const float ta = entry_of(nodes_[a]);
    const float tb = entry_of(nodes_[b]);
    // Push the farther child first so the nearer one is visited next.
    if (ta <= tb) {
      if (tb != kMiss) stack[top++] = {b, tb};
      if (ta != kMiss) stack[top++] = {a, ta};
    } else {
      if (ta != kMiss) stack[top++] = {a, ta};
      if (tb != kMiss) stack[top++] = {b, tb};
    }
  }
  if (!found) return std::nullopt;
  return Hit{best, best_id};
}

std::optional<Hit> Scene::CastAgainst(const std::uint32_t* ids, int count, const Eigen::Vector3f& o,
                                      const Eigen::Vector3f& d, float max_distance,
                                      float min_distance) const {
  float best = max_distance;
  std::optional<Hit> hit;
  for (int k = 0; k < count; ++k) {
    const Triangle& tri = triangles_[ids[k]];
    const Eigen::Vector3f e1 = tri.b - tri.a, e2 = tri.c - tri.a;
    const Eigen::Vector3f pv = d.cross(e2);
    const float det = e1.dot(pv);
    if (det > -1e-12f && det < 1e-12f) continue;
    const float inv_det = 1.0f / det;
    const Eigen::Vector3f tv = o - tri.a;
    const float u = tv.dot(pv) * inv_det;
    if (u < -kEdge || u > 1.0f + kEdge) continue;
    const Eigen::Vector3f qv = tv.cross(e1);
    const float v = d.dot(qv) * inv_det;
    if (v < -kEdge || u + v > 1.0f + kEdge) continue;
    const float t = e2.dot(qv) * inv_det;
    if (t > min_distance && t < best) {
      best = t;
      hit = Hit{t, ids[k]};
    }
  }
  return hit;
}

double Scene::DistanceTo(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::max();
  for (const auto& t : triangles_) {
    best = std::min(
        best, PointTriangleDistance(p, t.a.cast<double>(), t.b.cast<double>(), t.c.cast<double>()));
  }
  return best;
}

}  // namespace headway::sim
