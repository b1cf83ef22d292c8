#pragma once
// The simulated roadway as triangles with materials, and a ray caster over them (a bounding
// volume hierarchy built with the surface-area heuristic). World frame = the run's map frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

namespace headway::sim {

enum class Material : std::uint8_t {
  kFloor,
  kRock,       // walls: rock with coal bands
  kRoofMesh,   // roof: rock behind welded wire mesh
  kFace,       // the cutting face: coal
  kBoltPlate,  // roof bolt plates
  kSteel,      // conveyor frame, cable tray
  kBelt,       // conveyor belt
  kPaint,      // equipment
  kEnd,        // the far end behind the start
};

struct Triangle {
  Eigen::Vector3f a, b, c;  // metres, world frame
  Material material = Material::kRock;
};

struct Hit {
  float distance = 0.0f;  // metres along the (unit) ray direction
  std::uint32_t triangle = 0;
};

class Scene {
 public:
  Scene() = default;
  explicit Scene(std::vector<Triangle> triangles);

  // Nearest hit along origin + t * direction (unit) for t in (min_distance, max_distance).
  std::optional<Hit> Cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                          float max_distance, float min_distance = 1e-4f) const;

  // Nearest hit among the listed triangles only (for candidates from a visibility buffer).
  std::optional<Hit> CastAgainst(const std::uint32_t* ids, int count, const Eigen::Vector3f& origin,
                                 const Eigen::Vector3f& direction, float max_distance,
                                 float min_distance = 1e-4f) const;

  const std::vector<Triangle>& triangles() const { return triangles_; }
  // Unit normal of a triangle (orientation as built: facing into the roadway).
  const Eigen::Vector3f& Normal(std::uint32_t triangle) const { return normals_[triangle]; }
  // Distance from a point to the nearest triangle (brute force; for tests and checks).
  double DistanceTo(const Eigen::Vector3d& p) const;

 private:
  struct Node {
    Eigen::Vector3f lo, hi;
    std::uint32_t first = 0;  // left child, right = first + 1 (inner); first triangle (leaf)
    std::uint32_t count = 0;  // triangles in a leaf, 0 for an inner node
  };
  void Build();
  void BuildNode(std::uint32_t index, std::uint32_t begin, std::uint32_t end, int depth);

  std::vector<Triangle> triangles_;
  std::vector<Eigen::Vector3f> normals_;
  // Möller-Trumbore data per triangle in BVH order: vertex a and edges.
  struct Prepared {
    Eigen::Vector3f a, e1, e2;
    std::uint32_t id;
  };
  std::vector<Prepared> prepared_;
  std::vector<Node> nodes_;
};

}  // namespace headway::sim
