#include "texture.hpp"

#include <cmath>
#include <random>

namespace headway::sim::internal {
namespace {

inline float Smooth(float t) { return t * t * (3.0f - 2.0f * t); }
inline float Mix(float a, float b, float t) { return a + (b - a) * t; }

}  // namespace

Texturer::Texturer(std::uint64_t seed) {
  std::mt19937_64 rng(seed * 2654435761ULL + 99);
  std::array<std::uint8_t, 256> p;
  for (int i = 0; i < 256; ++i) p[i] = static_cast<std::uint8_t>(i);
  for (int i = 255; i > 0; --i) {
    std::swap(p[i], p[static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(i + 1))]);
  }
  for (int i = 0; i < 512; ++i) perm_[i] = p[i & 255];
  for (auto& v : values_) v = static_cast<float>(rng() >> 40) / 16777215.0f;
}

float Texturer::Noise(const Eigen::Vector3f& p) const {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  // The lattice repeats every 256 cells (85 m at the finest texture frequency used).
  const int ix = static_cast<int>(fx) & 255, iy = static_cast<int>(fy) & 255,
            iz = static_cast<int>(fz) & 255;
  const float tx = Smooth(p.x() - fx), ty = Smooth(p.y() - fy), tz = Smooth(p.z() - fz);
  auto v = [&](int dx, int dy, int dz) {
    return values_[perm_[perm_[perm_[ix + dx] + iy + dy] + iz + dz]];
  };
  const float x00 = Mix(v(0, 0, 0), v(1, 0, 0), tx), x10 = Mix(v(0, 1, 0), v(1, 1, 0), tx);
  const float x01 = Mix(v(0, 0, 1), v(1, 0, 1), tx), x11 = Mix(v(0, 1, 1), v(1, 1, 1), tx);
  return Mix(Mix(x00, x10, ty), Mix(x01, x11, ty), tz);
}

float Texturer::Fbm(const Eigen::Vector3f& p, int octaves) const {
  float sum = 0.0f, amp = 0.5f, norm = 0.0f;
  Eigen::Vector3f q = p;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * Noise(q);
    norm += amp;
    amp *= 0.5f;
    q = q * 2.03f + Eigen::Vector3f(17.1f, 5.3f, 11.7f);
  }
  return sum / norm;
}

Eigen::Vector3f Texturer::Albedo(Material m, const Eigen::Vector3f& p) const {
  switch (m) {
    case Material::kRock:
    case Material::kRoofMesh: {
      // Sandstone above and below an undulating coal seam; blotches and cracks give corners.
      const float undulation = Fbm(p * 0.3f, 2) - 0.5f;
      const float seam_top = 2.3f + 0.25f * undulation;
      const float seam_bottom = 0.7f - 0.2f * undulation;
      const bool coal = p.z() > seam_bottom && p.z() < seam_top && m == Material::kRock;
      const float n = Fbm(p * 3.0f, 3);
      Eigen::Vector3f c =
          coal ? Eigen::Vector3f(0.07f, 0.07f, 0.08f) : Eigen::Vector3f(0.42f, 0.37f, 0.30f);
      if (m == Material::kRoofMesh) c = Eigen::Vector3f(0.48f, 0.47f, 0.45f);  // shotcrete
      c *= (0.45f + 1.1f * n) * (0.8f + 0.4f * Noise(p * 13.0f));              // fine grain
      const float blot = Fbm(p * 1.7f + Eigen::Vector3f(3, 1, 7), 2);
      if (blot > 0.62f) c = coal ? Eigen::Vector3f(0.30f, 0.30f, 0.32f) : c * 1.6f;
      if (blot < 0.33f) c *= 0.45f;
      if (std::abs(Fbm(p * 0.9f + Eigen::Vector3f(1, 5, 2), 2) - 0.5f) < 0.012f) c *= 0.15f;
      if (m == Material::kRoofMesh) {
        // Welded wire mesh, 0.1 m squares, wires 8 mm.
        const float gx = std::abs(p.x() * 10.0f - std::round(p.x() * 10.0f));
        const float gy = std::abs(p.y() * 10.0f - std::round(p.y() * 10.0f));
        if (gx < 0.04f || gy < 0.04f) c = Eigen::Vector3f(0.62f, 0.60f, 0.55f);
      }
      return c.cwiseMin(1.0f);
    }
    case Material::kFloor: {
      const float n = Fbm(p * 2.0f, 3);
      Eigen::Vector3f c = Eigen::Vector3f(0.22f, 0.19f, 0.15f) * (0.5f + 1.0f * n);
      const float gravel = Noise(p * 14.0f);
      if (gravel > 0.78f) c = Eigen::Vector3f(0.5f, 0.47f, 0.42f) * (0.6f + gravel * 0.5f);
      if (Fbm(p * 0.8f, 2) < 0.35f) c *= 0.55f;  // puddles
      return c;
    }
    case Material::kFace: {
      const float n = Fbm(p * 4.0f, 3);
      Eigen::Vector3f c = Eigen::Vector3f(0.06f, 0.06f, 0.07f) * (0.6f + n);
      if (Noise(p * 9.0f) > 0.75f) c = Eigen::Vector3f(0.35f, 0.35f, 0.38f);  // glints
      // Picks' grooves from the cutting head.
      if (std::fmod(std::abs(p.z() * 6.0f + 2.0f * Noise(p * 0.7f)), 1.0f) < 0.12f) c *= 2.5f;
      return c.cwiseMin(1.0f);
    }
    case Material::kBoltPlate:
      return Eigen::Vector3f(0.55f, 0.55f, 0.52f) * (0.8f + 0.4f * Noise(p * 20.0f));
    case Material::kSteel: {
      Eigen::Vector3f c(0.55f, 0.45f, 0.12f);  // yellow-painted steel
      if (Fbm(p * 5.0f, 3) < 0.4f) c = Eigen::Vector3f(0.25f, 0.22f, 0.18f);  // dirt
      return c;
    }
    case Material::kBelt:
      return Eigen::Vector3f(0.05f, 0.05f, 0.05f) * (0.7f + 0.8f * Noise(p * 8.0f));
    case Material::kPaint: {
      Eigen::Vector3f c(0.10f, 0.35f, 0.15f);
      const float n = Fbm(p * 4.0f, 3);
      if (n < 0.38f) c = Eigen::Vector3f(0.2f, 0.18f, 0.15f);
      if (std::abs(p.z() - std::round(p.z() * 4.0f) / 4.0f) < 0.01f) c *= 0.3f;  // panel seams
      return c;
    }
    case Material::kEnd:
      return Eigen::Vector3f(0.12f, 0.12f, 0.12f) * (0.6f + Fbm(p * 3.0f, 3));
  }
  return Eigen::Vector3f(0.5f, 0.5f, 0.5f);
}

}  // namespace headway::sim::internal
