#pragma once
// Primary visibility for the camera by rasterising the scene's triangles into a pinhole grid
// that covers every pixel's ray (a z-buffer of triangle ids). It only proposes candidates: the
// renderer intersects each pixel's exact ray with the candidates of its 3x3 neighbourhood and
// falls back to the BVH when none is hit, so depth stays exact ray casting.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "headway/sim/scene.hpp"

namespace headway::sim::internal {

class VisibilityBuffer {
 public:
  // `rays`: unit ray per pixel in the camera frame (z forward), row-major width x height.
  VisibilityBuffer(const std::vector<Eigen::Vector3f>& rays, int width, int height);

  // Rasterises `scene` seen from a camera at `origin` with rotation R_W_C (columns: camera axes
  // in the scene frame), up to `far` metres.
  void Render(const Scene& scene, const Eigen::Matrix3f& R_W_C, const Eigen::Vector3f& origin,
              float far);

  // Distinct candidate triangles for a pixel (up to 9), nearest sample first.
  int Candidates(std::size_t pixel, std::uint32_t* out) const;

 private:
  int grid_w_ = 0, grid_h_ = 0;
  float scale_ = 1.0f;           // grid cells per unit of normalised image coordinate
  float x0_ = 0.0f, y0_ = 0.0f;  // normalised coordinates of grid cell (0, 0)'s centre
  std::vector<std::int32_t> cell_of_pixel_;
  std::vector<float> inv_depth_;
  std::vector<std::int32_t> id_;
};

}  // namespace headway::sim::internal
