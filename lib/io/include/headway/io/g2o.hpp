#pragma once
// Pose graphs in g2o text format: VERTEX_SE3:QUAT, EDGE_SE3:QUAT (21 upper-triangular
// information entries, translation first), VERTEX_SE2, EDGE_SE2 (6 entries: xx xy xt yy yt tt)
// and FIX. A file without vertex lines gets its initial guess by composing edges.

#include <filesystem>
#include <vector>

#include "headway/core/pose_graph.hpp"

namespace headway::io {

enum class G2oDimension { k2D, k3D };

// Looks at the element tags: 3D when it holds SE3 elements, 2D when SE2; throws DataError when it
// holds neither or both.
G2oDimension DetectG2oDimension(const std::filesystem::path& file);

template <typename Graph>
struct G2oFile {
  Graph graph;
  int composed_vertices = 0;            // vertices the file lacked, built by composing edges
  std::vector<std::size_t> edge_lines;  // the file's line of each edge of `graph`
};

// Throws DataError naming the edge's line when an information matrix is not positive
// semi-definite: optimised with its full information such an edge rewards error along some
// direction. (Some published benchmarks, cubicle, hold such matrices; SE-Sync's isotropic
// weights use only their blocks' traces.)
template <typename Graph>
void CheckFullInformation(const std::filesystem::path& file, const G2oFile<Graph>& g);

// Throws DataError naming the line on unknown tags, wrong field counts, non-numbers, zero
// quaternions, duplicate vertices, self-loop edges, non-finite or all-zero information, a FIX
// of no vertex, and (in a file that declares its vertices) an edge to an undeclared one.
G2oFile<core::PoseGraph3> ReadPoseGraph3(const std::filesystem::path& file);
G2oFile<core::PoseGraph2> ReadPoseGraph2(const std::filesystem::path& file);

void WritePoseGraph3(const std::filesystem::path& file, const core::PoseGraph3& graph);
void WritePoseGraph2(const std::filesystem::path& file, const core::PoseGraph2& graph);

}  // namespace headway::io
