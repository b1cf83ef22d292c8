#include "headway/eval/drift.hpp"

#include <gtest/gtest.h>

#include "headway/eval/ate.hpp"
#include "test_helpers.hpp"

namespace headway::eval {
namespace {

TEST(Drift, ScaleErrorGivesItsPercentage) {
  // A straight 30 m run; the estimate overestimates distance by 2 %.
  core::Trajectory gt, est;
  // Steps of 0.125 m keep the path lengths exact in binary floating point.
  for (int i = 0; i <= 240; ++i) {
    gt.Add(i * 0.1, core::Pose3(Eigen::Quaterniond::Identity(), {0, 0.125 * i, 0}));
    est.Add(i * 0.1, core::Pose3(Eigen::Quaterniond::Identity(), {0, 0.1275 * i, 0}));
  }
  const auto ate = ComputeAte(gt, est);
  const auto drift = ComputeDrift(gt, est, ate.pairs);
  ASSERT_EQ(drift.size(), 5u);
  for (const auto& d : drift) {
    EXPECT_NEAR(d.trans_pct, 2.0, 1e-6) << d.length_m;
    EXPECT_NEAR(d.rot_deg_per_m, 0.0, 1e-9);
    EXPECT_GT(d.segments, 0u);
  }
  EXPECT_EQ(drift[4].length_m, 20.0);
  DriftOptions longer;
  longer.lengths = {50.0};
  EXPECT_TRUE(ComputeDrift(gt, est, ate.pairs, longer).empty());  // longer than the path
}

TEST(Drift, HeadingDriftPerMetre) {
  // The estimate turns 1 degree per metre while the ground truth goes straight.
  core::Trajectory gt, est;
  core::Pose3 pose;
  const double step = 0.125;
  const core::Pose3 motion(
      Eigen::Quaterniond(Eigen::AngleAxisd(step * M_PI / 180.0, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(0, step, 0));
  for (int i = 0; i <= 200; ++i) {
    gt.Add(i, core::Pose3(Eigen::Quaterniond::Identity(), {0, step * i, 0}));
    est.Add(i, pose);
    pose = pose * motion;
  }
  const auto ate = ComputeAte(gt, est);
  DriftOptions options;
  options.lengths = {1.0, 5.0};
  const auto drift = ComputeDrift(gt, est, ate.pairs, options);
  ASSERT_EQ(drift.size(), 2u);
  EXPECT_NEAR(drift[0].rot_deg_per_m, 1.0, 1e-6);
  EXPECT_NEAR(drift[1].rot_deg_per_m, 1.0, 1e-6);
}

}  // namespace
}  // namespace headway::eval
