#include "headway/core/pose_graph.hpp"

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace headway::core {
namespace {

TEST(PoseGraph, ComposesMissingVerticesFromEdges) {
  PoseGraph3 g;
  const Pose3 step(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())),
                   Eigen::Vector3d(1, 0, 0));
  for (int i = 0; i < 4; ++i) g.edges.push_back({i, i + 1, step, Matrix6d::Identity()});
  // A loop edge written backwards must not disturb the chain.
  g.edges.push_back({4, 0, (step * step * step * step).Inverse(), Matrix6d::Identity()});
  EXPECT_EQ(ComposeMissingVertices(g), 5);
  testing::ExpectPoseNear(g.vertices.at(0), Pose3::Identity());
  testing::ExpectPoseNear(g.vertices.at(3), step * step * step, 1e-12, 1e-12);
}

TEST(PoseGraph, KeepsKnownVerticesAndStartsFromThem) {
  PoseGraph2 g;
  g.vertices[10] = Pose2(5, 5, 0);
  g.edges.push_back({10, 11, Pose2(1, 0, M_PI / 2), Eigen::Matrix3d::Identity()});
  g.edges.push_back({12, 11, Pose2(0, -1, 0), Eigen::Matrix3d::Identity()});
  EXPECT_EQ(ComposeMissingVertices(g), 2);
  EXPECT_NEAR(g.vertices.at(10).x(), 5, 1e-12);
  EXPECT_NEAR(g.vertices.at(11).x(), 6, 1e-12);
  // 12 = 11 * (12->11)^-1
  const Pose2 v12 = g.vertices.at(11) * Pose2(0, -1, 0).Inverse();
  EXPECT_NEAR(g.vertices.at(12).x(), v12.x(), 1e-12);
  EXPECT_NEAR(g.vertices.at(12).y(), v12.y(), 1e-12);
}

}  // namespace
}  // namespace headway::core
