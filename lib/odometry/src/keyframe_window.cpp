#include "keyframe_window.hpp"

#include <algorithm>

#include "headway/backend/optimize.hpp"

namespace headway::odometry::internal {

bool KeyframeWindow::Holds(std::size_t frame) const {
  return std::any_of(keyframes_.begin(), keyframes_.end(),
                     [frame](const Keyframe& k) { return k.frame == frame; });
}

std::vector<std::size_t> KeyframeWindow::Add(const core::Edge3& edge,
                                             const core::Matrix6d& covariance) {
  std::vector<std::size_t> dropped;
  if (!enabled()) return dropped;
  if (keyframes_.empty()) keyframes_.push_back({static_cast<std::size_t>(edge.from), {}});
  keyframes_.push_back({static_cast<std::size_t>(edge.to), covariance});
  edges_.push_back(edge);
  // The window holds the newest keyframe and `keyframes` partners besides its predecessor.
  const std::size_t size = static_cast<std::size_t>(options_.keyframes) + 2;
  while (keyframes_.size() > size) {
    dropped.push_back(keyframes_.front().frame);
    keyframes_.pop_front();
  }
  const auto oldest = static_cast<int>(keyframes_.front().frame);
  edges_.erase(std::remove_if(edges_.begin(), edges_.end(),
                              [oldest](const core::Edge3& e) { return e.from < oldest; }),
               edges_.end());
  return dropped;
}

std::vector<std::size_t> KeyframeWindow::Partners() const {
  std::vector<std::size_t> out;
  if (keyframes_.size() < 3) return out;
  for (std::size_t i = keyframes_.size() - 2; i-- > 0;) out.push_back(keyframes_[i].frame);
  return out;
}

bool KeyframeWindow::Offer(const core::Edge3& edge, const core::Matrix6d& covariance,
                           const std::vector<core::Pose3>& T) {
  // The chain's covariance between the two keyframes: the odometry edges' covariances summed
  // (their frames' rotations between them are small within a window).
  core::Matrix6d chain = core::Matrix6d::Zero();
  for (const Keyframe& k : keyframes_) {
    if (k.frame > static_cast<std::size_t>(edge.from) &&
        k.frame <= static_cast<std::size_t>(edge.to)) {
      chain += k.covariance;
    }
  }
  const core::Pose3 estimate =
      T[static_cast<std::size_t>(edge.from)].Inverse() * T[static_cast<std::size_t>(edge.to)];
  const core::Vector6d d = (estimate.Inverse() * edge.T_from_to).Log();
  const Eigen::LDLT<core::Matrix6d> ldlt(chain + covariance);
  if (ldlt.info() != Eigen::Success) return false;
  const double m = d.dot(ldlt.solve(d));
  if (!(m <= options_.gate)) return false;
  chi2_ += m;
  dof_ += 6.0;
  edges_.push_back(edge);
  return true;
}

void KeyframeWindow::Refine(std::vector<core::Pose3>* T) const {
  // Only the odometry edges between consecutive keyframes: the chain is already their optimum.
  if (keyframes_.size() < 3 || edges_.size() < keyframes_.size()) return;
  core::PoseGraph3 graph;
  for (const Keyframe& k : keyframes_) graph.vertices[static_cast<int>(k.frame)] = (*T)[k.frame];
  graph.edges = edges_;
  graph.fixed.insert(static_cast<int>(keyframes_.front().frame));
  backend::OptimizeOptions o;
  o.init = backend::Init::kFile;  // the chain is the start: the window moves little
  o.max_iterations = options_.iterations;
  const auto result = backend::OptimizePoseGraph(graph, o);
  for (const auto& [id, pose] : result.graph.vertices) (*T)[static_cast<std::size_t>(id)] = pose;
}

}  // namespace headway::odometry::internal
