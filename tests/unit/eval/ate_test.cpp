#include "headway/eval/ate.hpp"

#include <gtest/gtest.h>

#include <random>

#include "headway/io/trajectory_io.hpp"
#include "test_helpers.hpp"

namespace headway::eval {
namespace {

const core::Pose3 kRigid(
    Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, -2, 0.5).normalized())),
    Eigen::Vector3d(3.0, -1.0, 0.25));

core::Trajectory Moved(const core::Trajectory& t, const core::Pose3& T) { return t.Transformed(T); }

core::Trajectory Noisy(const core::Trajectory& t, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  core::Trajectory out;
  for (const auto& p : t) {
    out.Add(p.stamp, core::Pose3(p.pose.rotation(),
                                 p.pose.translation() + Eigen::Vector3d(n(rng), n(rng), n(rng))));
  }
  return out;
}

TEST(Ate, RigidCopyHasZeroError) {
  const auto gt = testing::MakeTrajectory(300);
  const AteResult r = ComputeAte(gt, Moved(gt, kRigid));
  EXPECT_EQ(r.error.count, 300u);
  EXPECT_LT(r.error.rmse, 1e-9);
  // The alignment undoes the motion.
  EXPECT_LE((r.alignment.rotation - kRigid.Inverse().RotationMatrix()).norm(), 1e-9);
}

TEST(Ate, Sim3RecoversScale) {
  const auto gt = testing::MakeTrajectory(200);
  core::Trajectory scaled;
  for (const auto& p : gt)
    scaled.Add(p.stamp, core::Pose3(p.pose.rotation(), 0.5 * p.pose.translation()));
  AteOptions options;
  options.sim3 = true;
  const AteResult r = ComputeAte(gt, Moved(scaled, kRigid), options);
  EXPECT_NEAR(r.alignment.scale, 2.0, 1e-9);
  EXPECT_LT(r.error.rmse, 1e-9);
  // A fixed --scale does the same without estimating it.
  AteOptions fixed;
  fixed.scale = 2.0;
  EXPECT_LT(ComputeAte(gt, scaled, fixed).error.rmse, 1e-9);
}

TEST(Ate, OffsetAndMaxDifference) {
  const auto gt = testing::MakeTrajectory(100, 30.0, 100.0);
  core::Trajectory shifted;
  for (const auto& p : gt) shifted.Add(p.stamp - 5.0, p.pose);
  EXPECT_THROW(ComputeAte(gt, shifted), std::invalid_argument);  // nothing associates
  AteOptions options;
  options.offset = 5.0;
  EXPECT_EQ(ComputeAte(gt, shifted, options).error.count, 100u);
}

TEST(Ate, RealGroundTruthRigidAndNoisyCopies) {
  HEADWAY_REQUIRE_DATA(file, "tum/rgbd_dataset_freiburg1_desk_excerpt9/groundtruth.txt");
  const auto gt = io::ReadTumTrajectory(file);
  EXPECT_LT(ComputeAte(gt, Moved(gt, kRigid)).error.rmse, 1e-6);
  // 1 cm Gaussian noise per axis: expected RMSE sqrt(3) cm; the alignment absorbs a little.
  const AteResult r = ComputeAte(gt, Moved(Noisy(gt, 0.01, 1), kRigid));
  EXPECT_NEAR(r.error.rmse, 0.0173205, 0.05 * 0.0173205);
}

}  // namespace
}  // namespace headway::eval
