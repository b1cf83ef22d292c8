#include "headway/eval/rpe.hpp"

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace headway::eval {
namespace {

TEST(Rpe, IdenticalTrajectoriesHaveZeroError) {
  const auto gt = testing::MakeTrajectory(100);
  const RpeResult r =
      ComputeRpe(gt, gt.Transformed(core::Pose3(
                         Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY())),
                         Eigen::Vector3d(1, 2, 3))));
  EXPECT_EQ(r.translation.count, 98u);  // n - 2 with delta 1 frame, as evaluate_rpe.py
  EXPECT_LT(r.translation.rmse, 1e-9);
  EXPECT_LT(r.rotation_deg.rmse, 1e-6);
}

TEST(Rpe, ConstantStepErrorIsMeasured) {
  // Ground truth moves 0.1 m per frame along x; the estimate 0.11 m: 1 cm error per frame pair.
  core::Trajectory gt, est;
  for (int i = 0; i < 50; ++i) {
    gt.Add(i * 0.1, core::Pose3(Eigen::Quaterniond::Identity(), {0.1 * i, 0, 0}));
    est.Add(i * 0.1, core::Pose3(Eigen::Quaterniond::Identity(), {0.11 * i, 0, 0}));
  }
  RpeOptions options;
  const RpeResult r = ComputeRpe(gt, est, options);
  EXPECT_NEAR(r.translation.rmse, 0.01, 1e-9);
  EXPECT_NEAR(r.translation.std, 0.0, 1e-9);
  EXPECT_NEAR(r.gt_translation.rmse, 0.1, 1e-9);
  options.delta = 5;  // frames
  EXPECT_NEAR(ComputeRpe(gt, est, options).translation.mean, 0.05, 1e-9);
  options.delta = 1.0;
  options.unit = DeltaUnit::kMetres;  // 1 m of estimated path = 9.09 frames -> 9 frames
  EXPECT_NEAR(ComputeRpe(gt, est, options).translation.mean, 0.09, 1e-9);
  options.unit = DeltaUnit::kSeconds;
  options.delta = 0.5;
  options.scale = 1.0 / 1.1;  // a fixed scale makes them agree
  EXPECT_LT(ComputeRpe(gt, est, options).translation.rmse, 1e-9);
}

TEST(Rpe, UnitNames) {
  DeltaUnit u;
  EXPECT_TRUE(ParseDeltaUnit("f", &u));
  EXPECT_EQ(u, DeltaUnit::kFrames);
  EXPECT_TRUE(ParseDeltaUnit("metres", &u));
  EXPECT_EQ(u, DeltaUnit::kMetres);
  EXPECT_FALSE(ParseDeltaUnit("parsecs", &u));
}

}  // namespace
}  // namespace headway::eval
