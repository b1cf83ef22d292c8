#include "headway/core/trajectory.hpp"

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace headway::core {
namespace {

TEST(Trajectory, InterpolatesBetweenPoses) {
  Trajectory t;
  t.Add(1.0, Pose3::Identity());
  t.Add(2.0, Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())),
                   Eigen::Vector3d(1, 0, 0)));
  const auto mid = t.At(1.25);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(mid->Angle(), 0.05, 1e-12);
  EXPECT_FALSE(t.At(0.99).has_value());
  EXPECT_FALSE(t.At(2.01).has_value());
  EXPECT_FALSE(t.At(1.5, 0.5).has_value());  // neighbours 1 s apart exceed max_gap
  EXPECT_TRUE(t.At(2.0).has_value());
}

TEST(Trajectory, NearestAndSorting) {
  Trajectory t;
  t.Add(3.0, Pose3::Identity());
  t.Add(1.0, Pose3::Identity());
  t.Add(2.0, Pose3::Identity());
  EXPECT_FALSE(t.IsSorted());
  t.SortByStamp();
  EXPECT_TRUE(t.IsSorted());
  EXPECT_EQ(*t.Nearest(1.4), 0u);
  EXPECT_EQ(*t.Nearest(1.6), 1u);
  EXPECT_EQ(*t.Nearest(-5), 0u);
  EXPECT_EQ(*t.Nearest(50), 2u);
  EXPECT_FALSE(Trajectory().Nearest(1.0).has_value());
}

TEST(Trajectory, LengthAndTransforms) {
  Trajectory t;
  t.Add(0, Pose3(Eigen::Quaterniond::Identity(), {0, 0, 0}));
  t.Add(1, Pose3(Eigen::Quaterniond::Identity(), {3, 4, 0}));
  EXPECT_NEAR(t.Length(), 5.0, 1e-12);
  const Pose3 T(Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ())), {1, 1, 1});
  EXPECT_NEAR(t.Transformed(T).Length(), 5.0, 1e-12);
  testing::ExpectPoseNear(t.RightMultiplied(T)[1].pose, t[1].pose * T);
}

}  // namespace
}  // namespace headway::core
