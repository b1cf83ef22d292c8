#pragma once
// Procedural solid textures (functions of the world position, so no texture coordinates are
// needed): rock with a coal seam and cracks, mesh-covered roof, muddy floor, coal face, metal.
// Albedo in linear RGB, 0..1.

#include <cstdint>

#include <Eigen/Core>

#include "headway/sim/scene.hpp"

namespace headway::sim::internal {

class Texturer {
 public:
  explicit Texturer(std::uint64_t seed) : seed_(static_cast<std::uint32_t>(seed * 2654435761u)) {}
  Eigen::Vector3f Albedo(Material material, const Eigen::Vector3f& p) const;

 private:
  float Noise(const Eigen::Vector3f& p) const;  // value noise in [0, 1]
  float Fbm(const Eigen::Vector3f& p, int octaves) const;
  std::uint32_t seed_;
};

}  // namespace headway::sim::internal
