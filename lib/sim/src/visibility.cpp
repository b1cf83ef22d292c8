#include "visibility.hpp"

#include <algorithm>
#include <cmath>

namespace headway::sim::internal {
namespace {

constexpr float kNear = 0.02f;

// Sutherland-Hodgman against z >= kNear; at most 4 vertices out of a triangle.
int ClipNear(const Eigen::Vector3f in[3], Eigen::Vector3f out[4]) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3f& a = in[i];
    const Eigen::Vector3f& b = in[(i + 1) % 3];
    const bool ain = a.z() >= kNear, bin = b.z() >= kNear;
    if (ain) out[n++] = a;
    if (ain != bin) {
      const float t = (kNear - a.z()) / (b.z() - a.z());
      out[n++] = a + t * (b - a);
    }
  }
  return n;
}

}  // namespace

VisibilityBuffer::VisibilityBuffer(const std::vector<Eigen::Vector3f>& rays, int width,
                                   int height) {
  float xmin = 1e9f, xmax = -1e9f, ymin = 1e9f, ymax = -1e9f, fmax = 0.0f;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const auto& r = rays[static_cast<std::size_t>(v) * width + u];
      const float x = r.x() / r.z(), y = r.y() / r.z();
      xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
      if (u + 1 < width) {
        const auto& q = rays[static_cast<std::size_t>(v) * width + u + 1];
        fmax = std::max(fmax, 1.0f / std::max(1e-6f, std::abs(q.x() / q.z() - x)));
      }
    }
  }
  // As fine as the finest pixel spacing, so no pixel shares a cell with its neighbour.
  scale_ = std::min(fmax, 4096.0f / std::max(xmax - xmin, ymax - ymin));
  x0_ = xmin - 2.0f / scale_;
  y0_ = ymin - 2.0f / scale_;
  grid_w_ = static_cast<int>(std::ceil((xmax - x0_) * scale_)) + 3;
  grid_h_ = static_cast<int>(std::ceil((ymax - y0_) * scale_)) + 3;
  cell_of_pixel_.resize(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const int gx = static_cast<int>(std::lround((rays[i].x() / rays[i].z() - x0_) * scale_));
    const int gy = static_cast<int>(std::lround((rays[i].y() / rays[i].z() - y0_) * scale_));
    cell_of_pixel_[i] = gy * grid_w_ + gx;
  }
  inv_depth_.assign(static_cast<std::size_t>(grid_w_) * grid_h_, 0.0f);
  id_.assign(inv_depth_.size(), -1);
}

void VisibilityBuffer::Render(const Scene& scene, const Eigen::Matrix3f& R_W_C,
                              const Eigen::Vector3f& origin, float far) {
  std::fill(inv_depth_.begin(), inv_depth_.end(), 1.0f / far);
  std::fill(id_.begin(), id_.end(), -1);
  const Eigen::Matrix3f R_C_W = R_W_C.transpose();
  const auto& tris = scene.triangles();
  for (std::uint32_t id = 0; id < tris.size(); ++id) {
    const Eigen::Vector3f in[3] = {R_C_W * (tris[id].a - origin), R_C_W * (tris[id].b - origin),
                                   R_C_W * (tris[id].c - origin)};
    if (in[0].z() < kNear && in[1].z() < kNear && in[2].z() < kNear) continue;
    if (in[0].z() > far && in[1].z() > far && in[2].z() > far) continue;
    Eigen::Vector3f poly[4];
    const int n = ClipNear(in, poly);
    if (n < 3) continue;
    // Screen position (grid units) and 1/z of each polygon vertex.
    float sx[4], sy[4], iz[4];
    float bx0 = 1e30f, bx1 = -1e30f, by0 = 1e30f, by1 = -1e30f;
    for (int k = 0; k < n; ++k) {
      iz[k] = 1.0f / poly[k].z();
      sx[k] = (poly[k].x() * iz[k] - x0_) * scale_;
      sy[k] = (poly[k].y() * iz[k] - y0_) * scale_;
      bx0 = std::min(bx0, sx[k]), bx1 = std::max(bx1, sx[k]);
      by0 = std::min(by0, sy[k]), by1 = std::max(by1, sy[k]);
    }
    const int gx0 = std::max(0, static_cast<int>(std::ceil(bx0 - 0.5f)));
    const int gx1 = std::min(grid_w_ - 1, static_cast<int>(std::floor(bx1 + 0.5f)));
    const int gy0 = std::max(0, static_cast<int>(std::ceil(by0 - 0.5f)));
    const int gy1 = std::min(grid_h_ - 1, static_cast<int>(std::floor(by1 + 0.5f)));
    if (gx0 > gx1 || gy0 > gy1) continue;
    // Fan triangulation of the clipped polygon; edge functions on cell centres.
    for (int k = 1; k + 1 < n; ++k) {
      const int i0 = 0, i1 = k, i2 = k + 1;
      const float area =
          (sx[i1] - sx[i0]) * (sy[i2] - sy[i0]) - (sy[i1] - sy[i0]) * (sx[i2] - sx[i0]);
      if (std::abs(area) < 1e-12f) continue;
      const float inv_area = 1.0f / area;
      const int tx0 =
          std::max(gx0, static_cast<int>(std::ceil(std::min({sx[i0], sx[i1], sx[i2]}))));
      const int tx1 =
          std::min(gx1, static_cast<int>(std::floor(std::max({sx[i0], sx[i1], sx[i2]}))));
      const int ty0 =
          std::max(gy0, static_cast<int>(std::ceil(std::min({sy[i0], sy[i1], sy[i2]}))));
      const int ty1 =
          std::min(gy1, static_cast<int>(std::floor(std::max({sy[i0], sy[i1], sy[i2]}))));
      for (int gy = ty0; gy <= ty1; ++gy) {
        const float py = static_cast<float>(gy);
        for (int gx = tx0; gx <= tx1; ++gx) {
          const float px = static_cast<float>(gx);
          const float w0 =
              ((sx[i1] - px) * (sy[i2] - py) - (sy[i1] - py) * (sx[i2] - px)) * inv_area;
          const float w1 =
              ((sx[i2] - px) * (sy[i0] - py) - (sy[i2] - py) * (sx[i0] - px)) * inv_area;
          const float w2 = 1.0f - w0 - w1;
          // A small tolerance: cells on a shared edge go to both triangles; the exact ray test
          // decides later.
          if (w0 < -1e-4f || w1 < -1e-4f || w2 < -1e-4f) continue;
          const float inv_z = w0 * iz[i0] + w1 * iz[i1] + w2 * iz[i2];
          const std::size_t cell = static_cast<std::size_t>(gy) * grid_w_ + gx;
          if (inv_z > inv_depth_[cell]) {
            inv_depth_[cell] = inv_z;
            id_[cell] = static_cast<std::int32_t>(id);
          }
        }
      }
    }
  }
}

int VisibilityBuffer::Candidates(std::size_t pixel, std::uint32_t* out) const {
  const int cell = cell_of_pixel_[pixel];
  const int gx = cell % grid_w_, gy = cell / grid_w_;
  int n = 0;
  auto add = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= grid_w_ || y >= grid_h_) return;
    const std::int32_t id = id_[static_cast<std::size_t>(y) * grid_w_ + x];
    if (id < 0) return;
    for (int k = 0; k < n; ++k) {
      if (out[k] == static_cast<std::uint32_t>(id)) return;
    }
    out[n++] = static_cast<std::uint32_t>(id);
  };
  add(gx, gy);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx || dy) add(gx + dx, gy + dy);
    }
  }
  return n;
}

}  // namespace headway::sim::internal
