// The front end's uncertainty: the motion prediction's covariance, the fusion of a match by its
// information (degenerate directions keep the prediction, the gate refuses what the prediction
// cannot explain), and a scan's own geometric information (flat along a corridor).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "../../../lib/laser/src/motion_fusion.hpp"
#include "../../../lib/laser/src/scan_matching.hpp"

namespace headway::laser::internal {
namespace {

TEST(MotionFusion, StepCovarianceGrowsWithTheStep) {
  MotionModelOptions m;
  const Eigen::Matrix3d still = StepCovariance(core::Pose2(), m);
  EXPECT_NEAR(std::sqrt(still(0, 0)), m.translation_floor, 1e-12);
  EXPECT_NEAR(std::sqrt(still(2, 2)), m.rotation_floor, 1e-12);
  const Eigen::Matrix3d metre = StepCovariance(core::Pose2(1.0, 0.0, 0.5), m);
  EXPECT_NEAR(std::sqrt(metre(0, 0)), m.translation_per_metre + m.translation_floor, 1e-12);
  EXPECT_NEAR(std::sqrt(metre(2, 2)),
              m.rotation_per_metre + 0.5 * m.rotation_per_radian + m.rotation_floor, 1e-12);
}

TEST(MotionFusion, HeadingUncertaintyMovesTheEndPointSideways) {
  // From (0, 0) heading along x with 0.1 rad of heading uncertainty, one metre forward: the end
  // point is uncertain by 0.1 m across the motion (y), not along it.
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  P(2, 2) = 0.01;
  const Eigen::Matrix3d out =
      PropagateCovariance(core::Pose2(), P, core::Pose2(1.0, 0.0, 0.0), Eigen::Matrix3d::Zero());
  EXPECT_NEAR(out(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(out(1, 1), 0.01, 1e-12);
  EXPECT_NEAR(out(1, 2), 0.01, 1e-12);
}

TEST(MotionFusion, DegenerateDirectionKeepsThePrediction) {
  // A corridor along x: the match knows y and the heading well and x not at all. It slid 0.3 m
  // along x and found y 2 cm off: the fused pose keeps the prediction's x and takes the match's y.
  const core::Pose2 predicted(10.0, 0.0, 0.0), matched(10.3, 0.02, 0.001);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
  const Eigen::Matrix3d L = Eigen::Vector3d(1e-3, 1e5, 1e6).asDiagonal();
  const Fusion f = FuseMatch(predicted, P, matched, L, 16.27);
  ASSERT_TRUE(f.accepted);
  EXPECT_TRUE(f.degenerate);
  EXPECT_NEAR(f.pose.x(), 10.0, 1e-9);
  EXPECT_NEAR(f.pose.y(), 0.02, 2e-3);
  EXPECT_NEAR(f.information(0, 0), 0.0, 1e-9);
  EXPECT_LT(f.covariance(1, 1), 1e-4);
  EXPECT_NEAR(f.covariance(0, 0), 0.01, 1e-12);  // nothing learnt along x
}

TEST(MotionFusion, GateRefusesWhatThePredictionCannotExplain) {
  // The match jumps 0.5 m across a direction it constrains while the prediction is good to
  // 5 cm: refused, the prediction kept.
  const core::Pose2 predicted(1.0, 2.0, 0.3), matched(1.0, 2.5, 0.3);
  const Eigen::Matrix3d P = Eigen::Vector3d(0.0025, 0.0025, 1e-4).asDiagonal();
  const Eigen::Matrix3d L = Eigen::Vector3d(1e4, 1e4, 1e6).asDiagonal();
  const Fusion refused = FuseMatch(predicted, P, matched, L, 16.27);
  EXPECT_FALSE(refused.accepted);
  EXPECT_GT(refused.chi2, 90.0);
  EXPECT_NEAR(refused.pose.y(), 2.0, 1e-12);
  // 5 cm is one standard deviation: accepted and drawn nearly onto the match.
  const Fusion taken = FuseMatch(predicted, P, core::Pose2(1.0, 2.05, 0.3), L, 16.27);
  EXPECT_TRUE(taken.accepted);
  EXPECT_FALSE(taken.degenerate);
  EXPECT_NEAR(taken.pose.y(), 2.05, 0.002);
}

// A laser at (x, 0) heading along x in a straight corridor 3 m wide and 200 m long, 1 degree
// beams over 180 degrees: the returns on the side walls.
std::vector<Eigen::Vector2d> CorridorScan(double noise, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, noise);
  std::vector<Eigen::Vector2d> points;
  for (int i = 1; i < 180; ++i) {
    const double a = -M_PI / 2 + i * M_PI / 180.0;
    if (std::abs(std::sin(a)) < 1e-9) continue;
    const double r = 1.5 / std::abs(std::sin(a));
    if (r > 30.0) continue;
    points.push_back((r + g(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return points;
}

TEST(ScanGeometry, CorridorConstrainsAcrossNotAlong) {
  std::mt19937 rng(3);
  const std::vector<Eigen::Vector2d> points = CorridorScan(0.01, rng);
  const double increment = M_PI / 180.0;
  const std::vector<Eigen::Vector2d> normals = ScanNormals(points, increment, 80.0 * M_PI / 180);
  // Grazing returns far along the walls get no normal; the near ones point across the corridor.
  int with = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (normals[i].isZero()) continue;
    ++with;
    EXPECT_GT(std::abs(normals[i].y()), 0.95) << "return " << i << " at " << points[i].transpose();
  }
  EXPECT_GT(with, 60);
  EXPECT_LT(with, static_cast<int>(points.size()));
  // Every return on its wall (distance 0, gradient across): the Hessian's x eigenvalue is tiny
  // against y's.
  const std::vector<double> distance(points.size(), 0.0);
  const std::vector<Eigen::Vector2d> gradient(points.size(), Eigen::Vector2d::Zero());
  const Geometry g = MatchGeometry(points, normals, distance, gradient, core::Pose2(), 0.09);
  EXPECT_EQ(g.inliers, with);
  EXPECT_LT(g.hessian(0, 0), 1e-2 * g.hessian(1, 1));
}

TEST(ScanGeometry, AWallAcrossTheCorridorConstrainsAlongIt) {
  // An end wall 5 m ahead closes the corridor: returns there point along x.
  std::vector<Eigen::Vector2d> points;
  for (int i = -40; i <= 40; ++i) points.emplace_back(5.0, i * 0.02);
  const std::vector<Eigen::Vector2d> normals =
      ScanNormals(points, 0.004, 80.0 * M_PI / 180);  // about 0.02 m apart at 5 m
  const std::vector<double> distance(points.size(), 0.0);
  const std::vector<Eigen::Vector2d> gradient(points.size(), Eigen::Vector2d::Zero());
  const Geometry g = MatchGeometry(points, normals, distance, gradient, core::Pose2(), 0.09);
  EXPECT_GT(g.inliers, 70);
  EXPECT_NEAR(g.hessian(0, 0), g.inliers, 1e-6 * g.inliers);
  EXPECT_NEAR(g.hessian(1, 1), 0.0, 1e-6 * g.inliers);
}

// A corridor 3 m wide closed by an end wall 5 m ahead, 1 degree beams, 1 cm range noise: the
// normals fitted across the two corners lie far off their line against the scan's median fit,
// the walls' own do not (front_end.normal_fit_ratio keeps the corners' out of the information).
TEST(ScanGeometry, NormalsFittedAcrossACornerFitWorseThanTheScansMedian) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector2d> points;
  for (int i = 1; i < 180; ++i) {
    const Eigen::Vector2d u(std::sin(i * M_PI / 180.0), -std::cos(i * M_PI / 180.0));
    // The first wall the beam meets: a side wall (|y| = 1.5) or the end wall (x = 5).
    const double to_side = 1.5 / std::max(1e-9, std::abs(u.y()));
    const double to_end = u.x() > 1e-9 ? 5.0 / u.x() : 1e9;
    points.push_back((std::min(to_side, to_end) + noise(rng)) * u);
  }
  std::vector<double> rms;
  const std::vector<Eigen::Vector2d> normals =
      ScanNormals(points, M_PI / 180.0, 80.0 * M_PI / 180.0, &rms);
  std::vector<double> fits;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!normals[i].isZero()) fits.push_back(rms[i]);
  }
  ASSERT_GT(fits.size(), 60u);
  std::nth_element(fits.begin(), fits.begin() + fits.size() / 2, fits.end());
  const double median = fits[fits.size() / 2];
  EXPECT_LT(median, 0.012);  // the range noise
  int corner = 0, wall = 0, wall_within = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (normals[i].isZero()) continue;
    const double to_corner = std::min((points[i] - Eigen::Vector2d(5.0, 1.5)).norm(),
                                      (points[i] - Eigen::Vector2d(5.0, -1.5)).norm());
    if (to_corner < 0.15) {
      ++corner;
      EXPECT_GT(rms[i], 2.0 * median) << "return " << i << " at " << points[i].transpose();
    } else if (to_corner > 1.2) {
      ++wall;
      wall_within += rms[i] <= 2.0 * median;
    }
  }
  EXPECT_GE(corner, 1);
  EXPECT_GT(wall, 40);
  EXPECT_GE(wall_within, 0.9 * wall);
}

}  // namespace
}  // namespace headway::laser::internal
