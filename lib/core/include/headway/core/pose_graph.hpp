#pragma once
// Pose graphs in 3D and 2D: vertices (absolute poses T_world_vertex), relative-pose edges with
// information matrices, and fixed vertices.

#include <map>
#include <set>
#include <vector>

#include "headway/core/pose.hpp"

namespace headway::core {

struct Edge3 {
  int from = 0;
  int to = 0;
  Pose3 T_from_to;                              // measurement
  Matrix6d information = Matrix6d::Identity();  // (translation, rotation) order
};

struct PoseGraph3 {
  std::map<int, Pose3> vertices;
  std::vector<Edge3> edges;
  std::set<int> fixed;
};

struct Edge2 {
  int from = 0;
  int to = 0;
  Pose2 T_from_to;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  // (x, y, theta) order
};

struct PoseGraph2 {
  std::map<int, Pose2> vertices;
  std::vector<Edge2> edges;
  std::set<int> fixed;
};

// Fills in vertices that edges name but the graph lacks, by composing edges breadth-first (in file
// order, either direction) from the known vertices; with none known, from the lowest-numbered
// vertex at the identity. A component no known vertex reaches starts at the identity.
// Returns how many vertices were added.
int ComposeMissingVertices(PoseGraph3& graph);
int ComposeMissingVertices(PoseGraph2& graph);

}  // namespace headway::core
