#pragma once
// `headway optimize`: pose-graph optimisation with Ceres (Levenberg-Marquardt, sparse normal
// Cholesky with SuiteSparse), SE(3) and SE(2), from a chordal initialisation.
//
// Residual of an edge i -> j with measurement T_ij: e_ij = log(T_ij^-1 T_i^-1 T_j)^v, weighted by
// the square root of its information matrix (the default), or, with Weights::kIsotropic, the
// SE-Sync objective's terms sqrt(kappa) (R_j - R_i R_ij) and sqrt(tau) (t_j - t_i - R_i t_ij).

#include <string>
#include <vector>

#include "headway/core/pose_graph.hpp"

namespace headway::backend {

enum class Weights { kFull, kIsotropic };
enum class Init { kFile, kChordal };
enum class Loss { kNone, kHuber, kCauchy };

struct OptimizeOptions {
  Weights weights = Weights::kFull;
  Init init = Init::kChordal;
  Loss loop_loss = Loss::kNone;  // on loop edges (those not between consecutive vertices)
  double loss_scale = 3.0;       // in units of the whitened residual (about sigmas)
  int max_iterations = 200;
  double function_tolerance = 1e-6;  // Ceres's defaults: enough for 0.1 % of the optimum
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  // Levenberg-Marquardt's first trust region. From the chordal initialisation a graph is near its
  // optimum, so the first steps are almost Gauss-Newton's (Ceres's default, 1e4, took 2-4 times
  // the iterations to the same cost); a failed step shrinks the region as usual.
  double initial_trust_region = 1e8;
  int threads = 1;  // one thread: the result does not depend on scheduling

  bool IsValid(std::string* why) const;
};

struct OptimizeSummary {
  double initial_cost = 0.0;  // Ceres's cost, 1/2 sum of squared residuals, at the start
  double final_cost = 0.0;
  double initial_objective = 0.0;  // the SE-Sync objective (no 1/2, isotropic kappa/tau)
  double final_objective = 0.0;
  int iterations = 0;
  double init_seconds = 0.0;  // chordal initialisation
  double solve_seconds = 0.0;
  bool converged = false;
  std::string termination;  // Ceres's message
  std::string full_report;  // Ceres's FullReport()
};

template <typename Graph>
struct OptimizeResult {
  Graph graph;  // same vertices and edges, optimised poses
  OptimizeSummary summary;
};

OptimizeResult<core::PoseGraph3> OptimizePoseGraph(const core::PoseGraph3& graph,
                                                   const OptimizeOptions& options = {});
OptimizeResult<core::PoseGraph2> OptimizePoseGraph(const core::PoseGraph2& graph,
                                                   const OptimizeOptions& options = {});

// Wheel odometry calibrated in the graph (Kümmerle et al., IROS 2011, reduced to the two
// systematic errors of a drive's dead reckoning): the true motion of an odometry step has
// `scale` times its translation and `heading_per_metre` x its distance (radians per metre of the
// odometry's distance, counter-clockwise) added to its rotation: a mean wheel radius read wrong,
// and two wheels of different radius (or a gyro's bias per metre).
struct OdometryCalibration {
  double scale = 1.0;
  double heading_per_metre = 0.0;
  // An odometry step T_prev_curr as the true motion this calibration says it was.
  core::Pose2 Corrected(const core::Pose2& step) const {
    return core::Pose2(scale * step.x(), scale * step.y(),
                       step.theta() + heading_per_metre * step.translation().norm());
  }
};
// The prior on the calibration, standard deviations: without it a run that never pins its
// motion (a featureless corridor from end to end) could not fix the calibration.
struct CalibrationPrior {
  OdometryCalibration mean;
  double scale_sigma = 0.1;
  double heading_per_metre_sigma = 0.05;
};

template <typename Graph>
struct CalibratedResult {
  Graph graph;
  OdometryCalibration calibration;
  OptimizeSummary summary;
};

// `graph` optimised together with `odometry` (measurements of wheel odometry between its
// vertices, each with its information) and one calibration shared by them, starting from the
// graph's poses and prior.mean (options.init is ignored). The graph's own edges are as in
// OptimizePoseGraph (loop losses on edges between non-consecutive vertices); odometry edges
// carry no loss.
CalibratedResult<core::PoseGraph2> OptimizeWithOdometryCalibration(
    const core::PoseGraph2& graph, const std::vector<core::Edge2>& odometry,
    const CalibrationPrior& prior, const OptimizeOptions& options = {});

// Chordal relaxation of the rotations (a linear least-squares problem, then projection onto
// SO(n)), then the translations by linear least squares with the rotations fixed. The first
// vertex (or the fixed ones) keep their pose.
core::PoseGraph3 ChordalInitialization(const core::PoseGraph3& graph);
core::PoseGraph2 ChordalInitialization(const core::PoseGraph2& graph);

// SE-Sync's objective (Rosen et al. 2019, eq. 12; kappa, tau from the information matrices as
// SE-Sync's reader computes them).
double SeSyncObjective(const core::PoseGraph3& graph);
double SeSyncObjective(const core::PoseGraph2& graph);

template <typename Io>
void Fields(Io& io, OptimizeOptions& o, std::string& weights, std::string& init,
            std::string& loss) {
  io.Section("optimize");
  io.Field("weights", weights);
  io.Field("init", init);
  io.Field("loop_loss", loss);
  io.Field("loss_scale", o.loss_scale);
  io.Field("max_iterations", o.max_iterations);
  io.Field("function_tolerance", o.function_tolerance);
  io.Field("gradient_tolerance", o.gradient_tolerance);
  io.Field("parameter_tolerance", o.parameter_tolerance);
  io.Field("initial_trust_region", o.initial_trust_region);
  io.Field("threads", o.threads);
  io.EndSection();
}

}  // namespace headway::backend
