#include "headway/backend/optimize.hpp"

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "headway/io/g2o.hpp"
#include "se3_error.hpp"
#include "test_helpers.hpp"

namespace headway::backend {
namespace {

// A loop of poses with exact edges plus one perturbed vertex guess: the optimum is the truth.
core::PoseGraph3 SquareLoop3(std::mt19937& rng) {
  core::PoseGraph3 g;
  const auto truth = testing::MakeTrajectory(40, 2.0);
  std::normal_distribution<double> n(0.0, 0.05);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    core::Vector6d xi;
    for (int k = 0; k < 6; ++k) xi[k] = i == 0 ? 0.0 : n(rng);
    g.vertices[static_cast<int>(i)] = truth[i].pose * core::Pose3::Exp(xi);
  }
  core::Matrix6d info = core::Matrix6d::Identity();
  info.topLeftCorner<3, 3>() *= 100.0;
  info.bottomRightCorner<3, 3>() *= 400.0;
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    g.edges.push_back({static_cast<int>(i), static_cast<int>(i + 1),
                       truth[i].pose.Inverse() * truth[i + 1].pose, info});
  }
  g.edges.push_back({39, 0, truth[39].pose.Inverse() * truth[0].pose, info});
  g.edges.push_back({10, 30, truth[10].pose.Inverse() * truth[30].pose, info});
  return g;
}

TEST(Optimize, ExactEdgesRecoverTheTruth3D) {
  std::mt19937 rng(1);
  const auto g = SquareLoop3(rng);
  const auto truth = testing::MakeTrajectory(40, 2.0);
  for (auto weights : {Weights::kFull, Weights::kIsotropic}) {
    for (auto init : {Init::kFile, Init::kChordal}) {
      OptimizeOptions o;
      o.weights = weights;
      o.init = init;
      const auto r = OptimizePoseGraph(g, o);
      EXPECT_LT(r.summary.final_objective, 1e-8);
      EXPECT_LT(r.summary.final_cost, 1e-8);
      for (int i : {5, 20, 39}) {
        testing::ExpectPoseNear(r.graph.vertices.at(i), truth[static_cast<std::size_t>(i)].pose,
                                1e-5, 1e-5);
      }
    }
  }
}

// The analytic edge error: its residual is ln(T_ij^-1 T_i^-1 T_j)^v and its Jacobians agree with
// numeric differentiation on Ceres's manifold, for small, large and near-pi rotations.
TEST(Optimize, AnalyticSe3EdgeJacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  auto random_xi = [&](double rot, double trans) {
    core::Vector6d xi;
    for (int k = 0; k < 3; ++k) xi[k] = trans * n(rng);
    for (int k = 3; k < 6; ++k) xi[k] = rot * n(rng);
    return xi;
  };
  const ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>> pose;
  const std::vector<const ceres::Manifold*> manifolds{&pose, &pose};
  for (const double error_angle : {0.0, 1e-6, 1e-3, 0.05, 0.5, 2.0, 3.1}) {
    for (int trial = 0; trial < 5; ++trial) {
      const core::Pose3 Ti = core::Pose3::Exp(random_xi(1.5, 3.0));
      const core::Pose3 T_ij = core::Pose3::Exp(random_xi(1.0, 2.0));
      core::Vector6d xi = random_xi(1.0, 0.5);
      xi.tail<3>() = xi.tail<3>().normalized() * error_angle;
      const core::Pose3 Tj = Ti * T_ij * core::Pose3::Exp(xi);
      core::Matrix6d sqrt_info = core::Matrix6d::Identity();
      backend::internal::Se3EdgeCost unit(T_ij, sqrt_info);
      std::array<double, 7> pi{Ti.rotation().x(),   Ti.rotation().y(),    Ti.rotation().z(),
                               Ti.rotation().w(),   Ti.translation().x(), Ti.translation().y(),
                               Ti.translation().z()};
      std::array<double, 7> pj{Tj.rotation().x(),   Tj.rotation().y(),    Tj.rotation().z(),
                               Tj.rotation().w(),   Tj.translation().x(), Tj.translation().y(),
                               Tj.translation().z()};
      const double* params[2] = {pi.data(), pj.data()};
      core::Vector6d r;
      ASSERT_TRUE(unit.Evaluate(params, r.data(), nullptr));
      EXPECT_LT((r - xi).norm(), 1e-9) << "angle " << error_angle;

      for (int k = 0; k < 6; ++k) {
        for (int l = k; l < 6; ++l) sqrt_info(k, l) = (k == l ? 3.0 : 0.0) + 0.3 * n(rng);
      }
      backend::internal::Se3EdgeCost cost(T_ij, sqrt_info);
      ceres::NumericDiffOptions numeric;
      numeric.ridders_relative_initial_step_size = 1e-3;
      ceres::GradientChecker checker(&cost, &manifolds, numeric);
      ceres::GradientChecker::ProbeResults results;
      EXPECT_TRUE(checker.Probe(params, 1e-6, &results))
          << "angle " << error_angle << ": " << results.error_log;
    }
  }
}

TEST(Optimize, ChordalInitialisationIsExactForConsistentRotations) {
  std::mt19937 rng(2);
  const auto g = SquareLoop3(rng);
  const auto init = ChordalInitialization(g);
  EXPECT_LT(SeSyncObjective(init), 1e-12);
}

TEST(Optimize, TwoDimensionalGraphs) {
  core::PoseGraph2 g;
  std::vector<core::Pose2> truth;
  for (int i = 0; i < 30; ++i) {
    const double a = 2 * M_PI * i / 30;
    truth.emplace_back(5 * std::cos(a), 5 * std::sin(a), a + M_PI / 2);
    g.vertices[i] = core::Pose2(truth.back().x() + 0.2 * (i % 3), truth.back().y(),
                                truth.back().theta() + 0.1 * (i % 2));
  }
  g.vertices[0] = truth[0];
  for (int i = 0; i < 30; ++i) {
    const int j = (i + 1) % 30;
    g.edges.push_back(
        {i, j, truth[static_cast<std::size_t>(i)].Inverse() * truth[static_cast<std::size_t>(j)],
         Eigen::Vector3d(50, 50, 200).asDiagonal()});
  }
  for (auto weights : {Weights::kFull, Weights::kIsotropic}) {
    OptimizeOptions o;
    o.weights = weights;
    const auto r = OptimizePoseGraph(g, o);
    EXPECT_LT(r.summary.final_objective, 1e-8);
    EXPECT_NEAR(r.graph.vertices.at(17).x(), truth[17].x(), 1e-5);
    EXPECT_NEAR(r.graph.vertices.at(17).theta(), truth[17].theta(), 1e-6);
  }
}

// Wheel odometry 5 % long that turns 0.026 rad left per metre driven (the seeded noisy odometry
// of the laser benchmarks, without its white noise), and exact relative poses every 5 m (a
// corner seen by the laser): the calibration and the poses between come out as the truth.
TEST(Optimize, OdometryCalibrationRecoversScaleAndHeadingBias) {
  std::vector<core::Pose2> truth{core::Pose2()};
  for (int i = 1; i <= 200; ++i) {
    truth.push_back(truth.back() * core::Pose2(0.25, 0.0, i < 100 ? 0.01 : -0.02));
  }
  core::PoseGraph2 g;
  std::vector<core::Edge2> odometry;
  core::Pose2 dead_reckoning;
  for (int i = 0; i <= 200; ++i) {
    if (i > 0) {
      const core::Pose2 step = truth[i - 1].Inverse() * truth[i];
      const double d = step.translation().norm();
      const core::Pose2 odo(1.05 * step.x(), 1.05 * step.y(), step.theta() + 0.026 * d);
      odometry.push_back({i - 1, i, odo, Eigen::Vector3d(800, 800, 2500).asDiagonal()});
      dead_reckoning = dead_reckoning * odo;
    }
    g.vertices[i] = dead_reckoning;
  }
  g.fixed.insert(0);
  for (int i = 0; i + 20 <= 200; i += 20) {
    g.edges.push_back({i, i + 20, truth[i].Inverse() * truth[i + 20],
                       Eigen::Vector3d(1e4, 1e4, 1e5).asDiagonal()});
  }
  OptimizeOptions o;
  o.init = Init::kFile;
  // The default prior (0.1 in scale, 0.05 rad/m) pulls the scale 0.05 % and the heading bias 1 %
  // toward none here (between pins the bias is seen only through the path's curvature). Ten
  // times wider, the truth comes out.
  const auto loose = OptimizeWithOdometryCalibration(g, odometry, {{}, 1.0, 0.5}, o);
  EXPECT_NEAR(loose.calibration.scale, 1.0 / 1.05, 1e-5);
  EXPECT_NEAR(loose.calibration.heading_per_metre, -0.026 / 1.05, 1e-5);
  const core::Pose2 step = loose.calibration.Corrected(odometry[150].T_from_to);
  const core::Pose2 true_step = truth[150].Inverse() * truth[151];
  EXPECT_NEAR((step.translation() - true_step.translation()).norm(), 0.0, 1e-5);
  EXPECT_NEAR(step.theta(), true_step.theta(), 1e-5);
  const auto r = OptimizeWithOdometryCalibration(g, odometry, CalibrationPrior{}, o);
  EXPECT_NEAR(r.calibration.scale, 1.0 / 1.05, 1e-3);
  EXPECT_NEAR(r.calibration.heading_per_metre, -0.026 / 1.05, 0.02 * 0.026 / 1.05);
  for (int i : {37, 110, 193}) {
    EXPECT_NEAR((r.graph.vertices.at(i).translation() - truth[i].translation()).norm(), 0.0, 2e-3)
        << i;
  }
  // Without the calibration the same odometry pulls the poses between the pins off the truth.
  core::PoseGraph2 plain = g;
  plain.edges.insert(plain.edges.end(), odometry.begin(), odometry.end());
  const auto p = OptimizePoseGraph(plain, o);
  EXPECT_GT((p.graph.vertices.at(110).translation() - truth[110].translation()).norm(), 0.01);
}

TEST(Optimize, RobustLossOnLoopsResistsAFalseLoop) {
  std::mt19937 rng(3);
  auto g = SquareLoop3(rng);
  const auto truth = testing::MakeTrajectory(40, 2.0);
  g.edges.push_back({5, 25, core::Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(3, 0, 0)),
                     core::Matrix6d::Identity() * 100});
  OptimizeOptions o;
  o.loop_loss = Loss::kCauchy;
  o.loss_scale = 1.0;
  const auto r = OptimizePoseGraph(g, o);
  testing::ExpectPoseNear(r.graph.vertices.at(25), truth[25].pose, 0.05, 0.02);
}

// The published SE-Sync optima (sesync_fstar.tsv): with isotropic weights the final objective
// must come within 0.1 %.
TEST(Optimize, ReachesTheSeSyncOptimaOnSmallBenchmarks) {
  HEADWAY_REQUIRE_DATA(tsv, "g2o/sesync_fstar.tsv");
  std::ifstream in(tsv);
  std::string line;
  std::map<std::string, double> fstar;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("dataset", 0) == 0) continue;
    std::istringstream ss(line);
    std::string dataset, file, dim;
    double poses, measurements, f_pdlgn, t_pdlgn, f_sesync;
    ss >> dataset >> file >> dim >> poses >> measurements >> f_pdlgn >> t_pdlgn >> f_sesync;
    fstar[file] = f_sesync;
  }
  OptimizeOptions o;
  o.weights = Weights::kIsotropic;
  for (const std::string file : {"intel.g2o", "CSAIL.g2o", "parking-garage.g2o"}) {
    ASSERT_TRUE(fstar.count(file)) << file;
    const auto path = tsv.parent_path() / file;
    double f = 0.0;
    if (io::DetectG2oDimension(path) == io::G2oDimension::k3D) {
      f = OptimizePoseGraph(io::ReadPoseGraph3(path).graph, o).summary.final_objective;
    } else {
      f = OptimizePoseGraph(io::ReadPoseGraph2(path).graph, o).summary.final_objective;
    }
    // f* is published to 4 significant digits.
    EXPECT_LT(f, fstar[file] * 1.001 + 5e-4 * fstar[file]) << file << ": " << f;
    EXPECT_GT(f, fstar[file] * 0.999 - 5e-4 * fstar[file]) << file << ": " << f;
  }
}

}  // namespace
}  // namespace headway::backend

#include "headway/backend/control_fit.hpp"

namespace headway::backend {
namespace {

TEST(ControlFit, RecoversARigidMotionAndReportsResiduals) {
  const core::Pose3 T(Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ())),
                      Eigen::Vector3d(500, -20, 3));
  std::vector<Eigen::Vector3d> map{{0, 0, 0}, {10, 0, 0}, {0, 5, 1}, {3, 3, 2}};
  std::vector<Eigen::Vector3d> mine;
  for (const auto& p : map) mine.push_back(T * p);
  const ControlFit fit = FitControlPoints(map, mine);
  testing::ExpectPoseNear(fit.T_mine_map, T, 1e-9, 1e-9);
  EXPECT_LT(fit.rms, 1e-9);
  mine[3].x() += 0.1;
  EXPECT_GT(FitControlPoints(map, mine).max, 0.01);
  EXPECT_THROW(
      FitControlPoints({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}),
      std::invalid_argument);
}

}  // namespace
}  // namespace headway::backend
