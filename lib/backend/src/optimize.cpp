#include "headway/backend/optimize.hpp"

#include <ceres/ceres.h>
#include <ceres/product_manifold.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "headway/core/options.hpp"
#include "se3_error.hpp"
#include "weights.hpp"

namespace headway::backend {
namespace {

using Clock = std::chrono::steady_clock;

// Upper-triangular square root of an information matrix (LLT; falls back to the diagonal).
template <int N>
Eigen::Matrix<double, N, N> SqrtInformation(const Eigen::Matrix<double, N, N>& info) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(info);
  if (llt.info() == Eigen::Success) return llt.matrixU();
  return info.diagonal().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

// SE-Sync's terms: sqrt(kappa) vec(R_j - R_i R_ij), sqrt(tau) (t_j - t_i - R_i t_ij).
struct IsotropicError3 {
  IsotropicError3(const core::Pose3& T_ij, double kappa, double tau)
      : R_ij(T_ij.RotationMatrix()),
        t_ij(T_ij.translation()),
        sk(std::sqrt(kappa)),
        st(std::sqrt(tau)) {}

  template <typename T>
  bool operator()(const T* pi, const T* pj, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qi(pi), qj(pj);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ti(pi + 4), tj(pj + 4);
    const Eigen::Matrix<T, 3, 3> Ri = qi.toRotationMatrix(), Rj = qj.toRotationMatrix();
    const Eigen::Matrix<T, 3, 3> D = Rj - Ri * R_ij.template cast<T>();
    for (int k = 0; k < 9; ++k) residual[k] = T(sk) * D(k % 3, k / 3);
    const Eigen::Matrix<T, 3, 1> dt = tj - ti - Ri * t_ij.template cast<T>();
    for (int k = 0; k < 3; ++k) residual[9 + k] = T(st) * dt(k);
    return true;
  }

  Eigen::Matrix3d R_ij;
  Eigen::Vector3d t_ij;
  double sk, st;
};

template <typename T>
T Wrap(const T& a) {
  // Shift by whole turns, decided on the value (the derivative is unchanged).
  const double v = ceres::internal::AsScalar(a);  // NOLINT
  return a - T(2.0 * M_PI * std::floor((v + M_PI) / (2.0 * M_PI)));
}

// SE(2): e = log(T_ij^-1 T_i^-1 T_j)^v = (V(theta)^-1 d, theta), for T_ij = (zx, zy, zth).
template <typename T>
Eigen::Matrix<T, 3, 1> Se2Error(const T* pi, const T* pj, const T& zx, const T& zy, const T& zth) {
  const T ci = ceres::cos(pi[2]), si = ceres::sin(pi[2]);
  const T dx = pj[0] - pi[0], dy = pj[1] - pi[1];
  const T rx = ci * dx + si * dy - zx, ry = -si * dx + ci * dy - zy;  // R_i^T d - t_ij
  const T ca = ceres::cos(zth), sa = ceres::sin(zth);
  const T ex = ca * rx + sa * ry, ey = -sa * rx + ca * ry;  // R_ij^T (...)
  const T theta = Wrap(pj[2] - pi[2] - zth);
  T a, b;
  if (ceres::abs(theta) < T(1e-6)) {
    a = T(1) - theta * theta / T(6);
    b = theta / T(2);
  } else {
    a = ceres::sin(theta) / theta;
    b = (T(1) - ceres::cos(theta)) / theta;
  }
  const T det = a * a + b * b;
  return {(a * ex + b * ey) / det, (-b * ex + a * ey) / det, theta};
}

struct FullError2 {
  FullError2(const core::Pose2& T_ij, const Eigen::Matrix3d& sqrt_info)
      : x(T_ij.x()), y(T_ij.y()), th(T_ij.theta()), sqrt_info(sqrt_info) {}

  template <typename T>
  bool operator()(const T* pi, const T* pj, T* residual) const {
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info.template cast<T>() * Se2Error(pi, pj, T(x), T(y), T(th));
    return true;
  }

  double x, y, th;
  Eigen::Matrix3d sqrt_info;
};

// An odometry edge through the calibration c = (scale, heading per metre): the measurement
// (scale t, theta + c1 |t|), then FullError2's residual.
struct CalibratedError2 {
  CalibratedError2(const core::Pose2& T_odo, const Eigen::Matrix3d& sqrt_info)
      : x(T_odo.x()),
        y(T_odo.y()),
        th(T_odo.theta()),
        distance(std::hypot(x, y)),
        sqrt_info(sqrt_info) {}

  template <typename T>
  bool operator()(const T* pi, const T* pj, const T* c, T* residual) const {
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info.template cast<T>() *
        Se2Error(pi, pj, c[0] * T(x), c[0] * T(y), T(th) + c[1] * T(distance));
    return true;
  }

  double x, y, th, distance;
  Eigen::Matrix3d sqrt_info;
};

struct CalibrationPriorError {
  explicit CalibrationPriorError(const CalibrationPrior& p) : p(p) {}
  template <typename T>
  bool operator()(const T* c, T* residual) const {
    residual[0] = (c[0] - T(p.mean.scale)) / T(p.scale_sigma);
    residual[1] = (c[1] - T(p.mean.heading_per_metre)) / T(p.heading_per_metre_sigma);
    return true;
  }
  CalibrationPrior p;
};

struct IsotropicError2 {
  IsotropicError2(const core::Pose2& T_ij, double kappa, double tau)
      : x(T_ij.x()),
        y(T_ij.y()),
        th(T_ij.theta()),
        sk(std::sqrt(2.0 * kappa)),
        st(std::sqrt(tau)) {}

  template <typename T>
  bool operator()(const T* pi, const T* pj, T* residual) const {
    // |R(a) - R(b)|_F^2 = 2 ((cos a - cos b)^2 + (sin a - sin b)^2).
    const T a = pi[2] + T(th);
    residual[0] = T(sk) * (ceres::cos(pj[2]) - ceres::cos(a));
    residual[1] = T(sk) * (ceres::sin(pj[2]) - ceres::sin(a));
    const T ci = ceres::cos(pi[2]), si = ceres::sin(pi[2]);
    residual[2] = T(st) * (pj[0] - pi[0] - (ci * T(x) - si * T(y)));
    residual[3] = T(st) * (pj[1] - pi[1] - (si * T(x) + ci * T(y)));
    return true;
  }

  double x, y, th, sk, st;
};

template <typename Graph>
bool IsLoop(const Graph& g, int from, int to) {
  auto it = g.vertices.find(std::min(from, to));
  if (it == g.vertices.end()) return true;
  ++it;
  return it == g.vertices.end() || it->first != std::max(from, to);
}

ceres::LossFunction* MakeLoss(const OptimizeOptions& o) {
  switch (o.loop_loss) {
    case Loss::kHuber:
      return new ceres::HuberLoss(o.loss_scale);
    case Loss::kCauchy:
      return new ceres::CauchyLoss(o.loss_scale);
    case Loss::kNone:
      return nullptr;
  }
  return nullptr;
}

ceres::Solver::Options SolverOptions(const OptimizeOptions& o) {
  ceres::Solver::Options s;
  s.minimizer_type = ceres::TRUST_REGION;
  s.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  s.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  s.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  s.max_num_iterations = o.max_iterations;
  s.function_tolerance = o.function_tolerance;
  s.gradient_tolerance = o.gradient_tolerance;
  s.parameter_tolerance = o.parameter_tolerance;
  s.num_threads = o.threads;
  s.logging_type = ceres::SILENT;
  s.initial_trust_region_radius = o.initial_trust_region;
  return s;
}

void Fill(OptimizeSummary& out, const ceres::Solver::Summary& s) {
  out.initial_cost = s.initial_cost;
  out.final_cost = s.final_cost;
  out.iterations = static_cast<int>(s.iterations.size()) - 1;
  out.converged = s.termination_type == ceres::CONVERGENCE;
  out.termination = s.message;
  out.solve_seconds = s.total_time_in_seconds;
  out.full_report = s.FullReport();
}

// Holds the fixed vertices (the first without any), solves, and writes the poses into `out`.
void SolveSe2(const core::PoseGraph2& input, const OptimizeOptions& o,
              std::map<int, std::array<double, 3>>& params, ceres::Problem& problem,
              OptimizeSummary& summary_out, core::PoseGraph2& out) {
  const std::set<int> fixed =
      input.fixed.empty() ? std::set<int>{input.vertices.begin()->first} : input.fixed;
  for (int id : fixed) {
    auto it = params.find(id);
    if (it != params.end() && problem.HasParameterBlock(it->second.data())) {
      problem.SetParameterBlockConstant(it->second.data());
    }
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(o), &problem, &summary);
  Fill(summary_out, summary);
  for (const auto& [id, p] : params) out.vertices[id] = core::Pose2(p[0], p[1], p[2]);
}

}  // namespace

bool OptimizeOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_iterations < 0) return fail("optimize.max_iterations >= 0");
  if (!(loss_scale > 0)) return fail("optimize.loss_scale > 0");
  if (!(initial_trust_region > 0)) return fail("optimize.initial_trust_region > 0");
  if (!(function_tolerance >= 0 && gradient_tolerance >= 0 && parameter_tolerance >= 0)) {
    return fail("optimize tolerances must not be negative");
  }
  if (threads < 1) return fail("optimize.threads >= 1");
  return true;
}

double SeSyncObjective(const core::PoseGraph3& g) {
  double f = 0.0;
  for (const auto& e : g.edges) {
    const auto w = internal::IsotropicWeights(e.information);
    const auto& Ti = g.vertices.at(e.from);
    const auto& Tj = g.vertices.at(e.to);
    const Eigen::Matrix3d Ri = Ti.RotationMatrix();
    f += w.kappa * (Tj.RotationMatrix() - Ri * e.T_from_to.RotationMatrix()).squaredNorm() +
         w.tau *
             (Tj.translation() - Ti.translation() - Ri * e.T_from_to.translation()).squaredNorm();
  }
  return f;
}

double SeSyncObjective(const core::PoseGraph2& g) {
  double f = 0.0;
  for (const auto& e : g.edges) {
    const auto w = internal::IsotropicWeights(e.information);
    const auto& Ti = g.vertices.at(e.from);
    const auto& Tj = g.vertices.at(e.to);
    const Eigen::Matrix2d Ri = Eigen::Rotation2Dd(Ti.theta()).toRotationMatrix();
    const Eigen::Matrix2d Rij = Eigen::Rotation2Dd(e.T_from_to.theta()).toRotationMatrix();
    const Eigen::Matrix2d Rj = Eigen::Rotation2Dd(Tj.theta()).toRotationMatrix();
    f += w.kappa * (Rj - Ri * Rij).squaredNorm() +
         w.tau *
             (Tj.translation() - Ti.translation() - Ri * e.T_from_to.translation()).squaredNorm();
  }
  return f;
}

OptimizeResult<core::PoseGraph3> OptimizePoseGraph(const core::PoseGraph3& input,
                                                   const OptimizeOptions& o) {
  core::RequireValid(o);
  OptimizeResult<core::PoseGraph3> result;
  const auto t0 = Clock::now();
  result.graph = o.init == Init::kChordal ? ChordalInitialization(input) : input;
  result.summary.init_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.summary.initial_objective = SeSyncObjective(input);
  // Parameter blocks: quaternion (x, y, z, w) and translation per vertex.
  std::map<int, std::array<double, 7>> params;
  for (const auto& [id, T] : result.graph.vertices) {
    const auto& q = T.rotation();
    const auto& t = T.translation();
    params[id] = {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
  }
  ceres::Problem problem;
  for (const auto& e : input.edges) {
    double* qi = params.at(e.from).data();
    double* qj = params.at(e.to).data();
    ceres::CostFunction* cost = nullptr;
    if (o.weights == Weights::kIsotropic) {
      const auto w = internal::IsotropicWeights(e.information);
      cost = new ceres::AutoDiffCostFunction<IsotropicError3, 12, 7, 7>(
          new IsotropicError3(e.T_from_to, w.kappa, w.tau));
    } else {
      cost = new internal::Se3EdgeCost(e.T_from_to, SqrtInformation<6>(e.information));
    }
    ceres::LossFunction* loss = IsLoop(input, e.from, e.to) ? MakeLoss(o) : nullptr;
    problem.AddResidualBlock(cost, loss, qi, qj);
  }
  for (auto& [id, p] : params) {
    if (!problem.HasParameterBlock(p.data())) continue;
    problem.SetManifold(
        p.data(),
        new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>());
  }
  const std::set<int> fixed =
      input.fixed.empty() ? std::set<int>{input.vertices.begin()->first} : input.fixed;
  for (int id : fixed) {
    auto it = params.find(id);
    if (it == params.end() || !problem.HasParameterBlock(it->second.data())) continue;
    problem.SetParameterBlockConstant(it->second.data());
  }
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(o), &problem, &summary);
  Fill(result.summary, summary);
  for (const auto& [id, p] : params) {
    result.graph.vertices[id] =
        core::Pose3(Eigen::Quaterniond(p[3], p[0], p[1], p[2]), Eigen::Vector3d(p[4], p[5], p[6]));
  }
  result.summary.final_objective = SeSyncObjective(result.graph);
  return result;
}

OptimizeResult<core::PoseGraph2> OptimizePoseGraph(const core::PoseGraph2& input,
                                                   const OptimizeOptions& o) {
  core::RequireValid(o);
  OptimizeResult<core::PoseGraph2> result;
  const auto t0 = Clock::now();
  result.graph = o.init == Init::kChordal ? ChordalInitialization(input) : input;
  result.summary.init_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.summary.initial_objective = SeSyncObjective(input);
  std::map<int, std::array<double, 3>> params;
  for (const auto& [id, T] : result.graph.vertices) params[id] = {T.x(), T.y(), T.theta()};
  ceres::Problem problem;
  for (const auto& e : input.edges) {
    ceres::CostFunction* cost = nullptr;
    if (o.weights == Weights::kIsotropic) {
      const auto w = internal::IsotropicWeights(e.information);
      cost = new ceres::AutoDiffCostFunction<IsotropicError2, 4, 3, 3>(
          new IsotropicError2(e.T_from_to, w.kappa, w.tau));
    } else {
      cost = new ceres::AutoDiffCostFunction<FullError2, 3, 3, 3>(
          new FullError2(e.T_from_to, SqrtInformation<3>(e.information)));
    }
    ceres::LossFunction* loss = IsLoop(input, e.from, e.to) ? MakeLoss(o) : nullptr;
    problem.AddResidualBlock(cost, loss, params.at(e.from).data(), params.at(e.to).data());
  }
  SolveSe2(input, o, params, problem, result.summary, result.graph);
  result.summary.final_objective = SeSyncObjective(result.graph);
  return result;
}

CalibratedResult<core::PoseGraph2> OptimizeWithOdometryCalibration(
    const core::PoseGraph2& input, const std::vector<core::Edge2>& odometry,
    const CalibrationPrior& prior, const OptimizeOptions& o) {
  core::RequireValid(o);
  if (!(prior.scale_sigma > 0.0 && prior.heading_per_metre_sigma > 0.0)) {
    throw std::invalid_argument("odometry calibration: prior sigmas must be > 0");
  }
  CalibratedResult<core::PoseGraph2> result;
  result.graph = input;
  result.summary.initial_objective = SeSyncObjective(input);
  std::map<int, std::array<double, 3>> params;
  for (const auto& [id, T] : input.vertices) params[id] = {T.x(), T.y(), T.theta()};
  std::array<double, 2> c = {prior.mean.scale, prior.mean.heading_per_metre};
  ceres::Problem problem;
  for (const auto& e : input.edges) {
    ceres::LossFunction* loss = IsLoop(input, e.from, e.to) ? MakeLoss(o) : nullptr;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FullError2, 3, 3, 3>(
                                 new FullError2(e.T_from_to, SqrtInformation<3>(e.information))),
                             loss, params.at(e.from).data(), params.at(e.to).data());
  }
  for (const auto& e : odometry) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<CalibratedError2, 3, 3, 3, 2>(
            new CalibratedError2(e.T_from_to, SqrtInformation<3>(e.information))),
        nullptr, params.at(e.from).data(), params.at(e.to).data(), c.data());
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CalibrationPriorError, 2, 2>(
                               new CalibrationPriorError(prior)),
                           nullptr, c.data());
  SolveSe2(input, o, params, problem, result.summary, result.graph);
  result.calibration = {c[0], c[1]};
  result.summary.final_objective = SeSyncObjective(result.graph);
  return result;
}

}  // namespace headway::backend
