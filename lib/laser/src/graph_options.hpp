#pragma once
// How the laser SLAM optimises its pose graphs, during the run and in the refinement.

#include "headway/backend/optimize.hpp"

namespace headway::laser::internal {

// Levenberg-Marquardt from the graph's own poses (the front end's, or the last optimum), not a
// chordal initialisation, with Ceres's default first trust region (the figures in docs/maps.md
// were measured with it) and a robust loss (Huber unless given) at `loss_scale` sigmas on the
// edges between non-consecutive nodes.
inline backend::OptimizeOptions GraphOptions(double loss_scale,
                                             backend::Loss loss = backend::Loss::kHuber) {
  backend::OptimizeOptions opt;
  opt.init = backend::Init::kFile;
  opt.loop_loss = loss;
  opt.loss_scale = loss_scale;
  opt.max_iterations = 50;
  opt.initial_trust_region = 1e4;
  return opt;
}

}  // namespace headway::laser::internal
