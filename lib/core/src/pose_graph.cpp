#include "headway/core/pose_graph.hpp"

#include <deque>

namespace headway::core {
namespace {

// Breadth-first composition shared by the 3D and 2D graphs.
template <typename Graph>
int ComposeMissing(Graph& graph) {
  std::map<int, std::vector<std::size_t>> incident;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    incident[graph.edges[k].from].push_back(k);
    incident[graph.edges[k].to].push_back(k);
  }
  int added = 0;
  using PoseT = typename decltype(graph.vertices)::mapped_type;
  std::deque<int> queue;
  for (const auto& [id, pose] : graph.vertices) queue.push_back(id);
  // With no vertices at all, the lowest-numbered vertex of any edge is the origin.
  if (queue.empty() && !incident.empty()) {
    graph.vertices[incident.begin()->first] = PoseT();
    queue.push_back(incident.begin()->first);
    ++added;
  }
  while (true) {
    while (!queue.empty()) {
      const int id = queue.front();
      queue.pop_front();
      for (std::size_t k : incident[id]) {
        const auto& e = graph.edges[k];
        const int other = (e.from == id) ? e.to : e.from;
        if (graph.vertices.count(other)) continue;
        const PoseT& here = graph.vertices.at(id);
        graph.vertices[other] = (e.from == id) ? here * e.T_from_to : here * e.T_from_to.Inverse();
        queue.push_back(other);
        ++added;
      }
    }
    // A component not connected to any known vertex starts at the identity.
    int seed = -1;
    for (const auto& [id, ks] : incident) {
      if (!graph.vertices.count(id)) {
        seed = id;
        break;
      }
    }
    if (seed < 0) break;
    graph.vertices[seed] = PoseT();
    queue.push_back(seed);
    ++added;
  }
  return added;
}

}  // namespace

int ComposeMissingVertices(PoseGraph3& graph) { return ComposeMissing(graph); }
int ComposeMissingVertices(PoseGraph2& graph) { return ComposeMissing(graph); }

}  // namespace headway::core
