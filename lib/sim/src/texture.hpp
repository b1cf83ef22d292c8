#pragma once
// Procedural solid textures (functions of the world position, so no texture coordinates are
// needed): rock with a coal seam and cracks, mesh-covered roof, muddy floor, coal face, metal.
// Albedo in linear RGB, 0..1.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "headway/sim/scene.hpp"

namespace headway::sim::internal {

class Texturer {
 public:
  explicit Texturer(std::uint64_t seed);
  Eigen::Vector3f Albedo(Material material, const Eigen::Vector3f& p) const;

 private:
  float Noise(const Eigen::Vector3f& p) const;  // value noise in [0, 1]
  float Fbm(const Eigen::Vector3f& p, int octaves) const;
  // Perlin-style lattice: a seeded permutation (doubled to avoid wrapping) and lattice values.
  std::array<std::uint8_t, 512> perm_{};
  std::array<float, 256> values_{};
};

}  // namespace headway::sim::internal
