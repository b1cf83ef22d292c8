#include "headway/io/g2o.hpp"

#include <Eigen/Eigenvalues>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "text_reader.hpp"

namespace headway::io {
namespace {

bool Is3dTag(std::string_view t) { return t == "VERTEX_SE3:QUAT" || t == "EDGE_SE3:QUAT"; }
bool Is2dTag(std::string_view t) { return t == "VERTEX_SE2" || t == "EDGE_SE2"; }

int VertexId(const internal::LineParser& p, std::size_t i) {
  const long long id = p.Int(i);
  if (id < 0 || id > 2147483647LL) p.Fail("vertex id out of range");
  return static_cast<int>(id);
}

// Reads `n` upper-triangular entries from field `first` into a symmetric matrix.
template <int N>
Eigen::Matrix<double, N, N> UpperTriangular(const internal::LineParser& p, std::size_t first) {
  Eigen::Matrix<double, N, N> m;
  std::size_t k = first;
  for (int r = 0; r < N; ++r) {
    for (int c = r; c < N; ++c) {
      m(r, c) = m(c, r) = p.Double(k++);
    }
  }
  for (int r = 0; r < N; ++r) {
    if (m(r, r) < 0) p.Fail("information matrix has a negative diagonal entry");
  }
  // An edge that knows nothing at all constrains nothing (its vertices' poses would be NaN).
  if (!(m.cwiseAbs().maxCoeff() > 0.0))
    p.Fail("information matrix is zero: the edge constrains nothing");
  return m;
}

// After reading: every FIX names a vertex, and where the file declares vertices, every edge ends
// at declared ones (only a file without VERTEX lines has its vertices composed from the edges).
template <typename Graph>
void CheckReferences(const std::filesystem::path& file, const Graph& graph,
                     const std::vector<std::size_t>& edge_lines,
                     const std::vector<std::pair<int, std::size_t>>& fix_lines) {
  if (!graph.vertices.empty()) {
    for (std::size_t k = 0; k < graph.edges.size(); ++k) {
      for (int id : {graph.edges[k].from, graph.edges[k].to}) {
        if (!graph.vertices.count(id)) {
          throw DataError(
              file, edge_lines[k],
              "edge to vertex " + std::to_string(id) + ", which the file does not declare");
        }
      }
    }
  }
  for (const auto& [id, line] : fix_lines) {
    bool known = graph.vertices.count(id) > 0;
    for (const auto& e : graph.edges) known = known || e.from == id || e.to == id;
    if (!known)
      throw DataError(file, line, "FIX of vertex " + std::to_string(id) + ", which does not exist");
  }
}

void CheckEdgeEnds(const internal::LineParser& p, int from, int to) {
  if (from == to) p.Fail("edge connects vertex " + std::to_string(from) + " to itself");
}

}  // namespace

template <typename Graph>
void CheckFullInformation(const std::filesystem::path& file, const G2oFile<Graph>& g) {
  for (std::size_t k = 0; k < g.graph.edges.size(); ++k) {
    const auto& m = g.graph.edges[k].information;
    const Eigen::SelfAdjointEigenSolver<std::decay_t<decltype(m)>> eig(m);
    const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
    if (eig.eigenvalues().minCoeff() < -1e-9 * largest) {
      throw DataError(file, k < g.edge_lines.size() ? g.edge_lines[k] : 0,
                      "information matrix is not positive semi-definite (smallest eigenvalue " +
                          std::to_string(eig.eigenvalues().minCoeff()) +
                          "); --weights isotropic uses only its traces");
    }
  }
}
template void CheckFullInformation(const std::filesystem::path&, const G2oFile<core::PoseGraph2>&);
template void CheckFullInformation(const std::filesystem::path&, const G2oFile<core::PoseGraph3>&);

G2oDimension DetectG2oDimension(const std::filesystem::path& file) {
  bool has2 = false, has3 = false;
  for (const auto& tag : internal::ReadFirstTokens(file)) {
    has2 |= Is2dTag(tag);
    has3 |= Is3dTag(tag);
  }
  if (has2 && has3) throw DataError(file, "", "mixes SE2 and SE3 elements");
  if (!has2 && !has3) throw DataError(file, "", "holds no SE2 or SE3 vertex or edge");
  return has3 ? G2oDimension::k3D : G2oDimension::k2D;
}

G2oFile<core::PoseGraph3> ReadPoseGraph3(const std::filesystem::path& file) {
  G2oFile<core::PoseGraph3> result;
  auto& graph = result.graph;
  std::vector<std::size_t> edge_lines;
  std::vector<std::pair<int, std::size_t>> fix_lines;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    const std::string_view tag = line.tokens[0];
    if (tag == "VERTEX_SE3:QUAT") {
      p.ExpectCount(9, "VERTEX_SE3:QUAT id tx ty tz qx qy qz qw");
      const int id = VertexId(p, 1);
      const Eigen::Quaterniond q(p.Double(8), p.Double(5), p.Double(6), p.Double(7));
      if (q.norm() < 1e-9) p.Fail("zero quaternion");
      if (!graph.vertices.emplace(id, core::Pose3(q, {p.Double(2), p.Double(3), p.Double(4)}))
               .second) {
        p.Fail("vertex " + std::to_string(id) + " defined twice");
      }
    } else if (tag == "EDGE_SE3:QUAT") {
      p.ExpectCount(31, "EDGE_SE3:QUAT i j tx ty tz qx qy qz qw + 21 information entries");
      core::Edge3 e;
      e.from = VertexId(p, 1);
      e.to = VertexId(p, 2);
      CheckEdgeEnds(p, e.from, e.to);
      const Eigen::Quaterniond q(p.Double(9), p.Double(6), p.Double(7), p.Double(8));
      if (q.norm() < 1e-9) p.Fail("zero quaternion");
      e.T_from_to = core::Pose3(q, {p.Double(3), p.Double(4), p.Double(5)});
      e.information = UpperTriangular<6>(p, 10);
      graph.edges.push_back(e);
      edge_lines.push_back(line.number);
      result.edge_lines.push_back(line.number);
    } else if (tag == "FIX") {
      p.ExpectAtLeast(2, "FIX id ...");
      for (std::size_t i = 1; i < p.size(); ++i) {
        graph.fixed.insert(VertexId(p, i));
        fix_lines.push_back({VertexId(p, i), line.number});
      }
    } else if (Is2dTag(tag)) {
      p.Fail("2D element " + std::string(tag) + " in a 3D pose graph");
    } else {
      p.Fail("unsupported g2o element '" + std::string(tag) + "'");
    }
  }
  CheckReferences(file, graph, edge_lines, fix_lines);
  result.composed_vertices = core::ComposeMissingVertices(graph);
  if (graph.vertices.empty()) throw DataError(file, "", "the pose graph is empty");
  return result;
}

G2oFile<core::PoseGraph2> ReadPoseGraph2(const std::filesystem::path& file) {
  G2oFile<core::PoseGraph2> result;
  auto& graph = result.graph;
  std::vector<std::size_t> edge_lines;
  std::vector<std::pair<int, std::size_t>> fix_lines;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    const std::string_view tag = line.tokens[0];
    if (tag == "VERTEX_SE2") {
      p.ExpectCount(5, "VERTEX_SE2 id x y theta");
      const int id = VertexId(p, 1);
      if (!graph.vertices.emplace(id, core::Pose2(p.Double(2), p.Double(3), p.Double(4))).second) {
        p.Fail("vertex " + std::to_string(id) + " defined twice");
      }
    } else if (tag == "EDGE_SE2") {
      p.ExpectCount(12, "EDGE_SE2 i j dx dy dtheta + 6 information entries");
      core::Edge2 e;
      e.from = VertexId(p, 1);
      e.to = VertexId(p, 2);
      CheckEdgeEnds(p, e.from, e.to);
      e.T_from_to = core::Pose2(p.Double(3), p.Double(4), p.Double(5));
      e.information = UpperTriangular<3>(p, 6);
      graph.edges.push_back(e);
      edge_lines.push_back(line.number);
      result.edge_lines.push_back(line.number);
    } else if (tag == "FIX") {
      p.ExpectAtLeast(2, "FIX id ...");
      for (std::size_t i = 1; i < p.size(); ++i) {
        graph.fixed.insert(VertexId(p, i));
        fix_lines.push_back({VertexId(p, i), line.number});
      }
    } else if (Is3dTag(tag)) {
      p.Fail("3D element " + std::string(tag) + " in a 2D pose graph");
    } else {
      p.Fail("unsupported g2o element '" + std::string(tag) + "'");
    }
  }
  CheckReferences(file, graph, edge_lines, fix_lines);
  result.composed_vertices = core::ComposeMissingVertices(graph);
  if (graph.vertices.empty()) throw DataError(file, "", "the pose graph is empty");
  return result;
}

namespace {

// " %.12g" of v, through std::to_chars: the same text, several times faster than snprintf (a
// large graph writes a few hundred thousand numbers).
void PutNumber(std::ostream& out, double v) {
  char buf[64];
  buf[0] = ' ';
  const auto end = std::to_chars(buf + 1, buf + sizeof(buf), v, std::chars_format::general, 12);
  out.write(buf, end.ptr - buf);
}

}  // namespace

void WritePoseGraph3(const std::filesystem::path& file, const core::PoseGraph3& graph) {
  WriteAtomically(file, [&](std::ostream& out) {
    auto put = [&](double v) {
      if (!std::isfinite(v)) {
        throw std::runtime_error("refusing to write " + file.string() + ": a non-finite number");
      }
      PutNumber(out, v);
    };
    for (const auto& [id, T] : graph.vertices) {
      out << "VERTEX_SE3:QUAT " << id;
      const auto& t = T.translation();
      const auto& q = T.rotation();
      for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) put(v);
      out << '\n';
    }
    for (const auto& e : graph.edges) {
      out << "EDGE_SE3:QUAT " << e.from << ' ' << e.to;
      const auto& t = e.T_from_to.translation();
      const auto& q = e.T_from_to.rotation();
      for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) put(v);
      for (int r = 0; r < 6; ++r) {
        for (int c = r; c < 6; ++c) put(e.information(r, c));
      }
      out << '\n';
    }
    for (int id : graph.fixed) out << "FIX " << id << '\n';
  });
}

void WritePoseGraph2(const std::filesystem::path& file, const core::PoseGraph2& graph) {
  WriteAtomically(file, [&](std::ostream& out) {
    auto put = [&](double v) {
      if (!std::isfinite(v)) {
        throw std::runtime_error("refusing to write " + file.string() + ": a non-finite number");
      }
      PutNumber(out, v);
    };
    for (const auto& [id, T] : graph.vertices) {
      out << "VERTEX_SE2 " << id;
      for (double v : {T.x(), T.y(), T.theta()}) put(v);
      out << '\n';
    }
    for (const auto& e : graph.edges) {
      out << "EDGE_SE2 " << e.from << ' ' << e.to;
      for (double v : {e.T_from_to.x(), e.T_from_to.y(), e.T_from_to.theta()}) put(v);
      for (int r = 0; r < 3; ++r) {
        for (int c = r; c < 3; ++c) put(e.information(r, c));
      }
      out << '\n';
    }
    for (int id : graph.fixed) out << "FIX " << id << '\n';
  });
}

}  // namespace headway::io
