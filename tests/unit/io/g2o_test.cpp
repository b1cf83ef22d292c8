#include "headway/io/g2o.hpp"

#include <gtest/gtest.h>

#include "headway/io/error.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

using testing::TempDir;
using testing::WriteText;

TEST(G2o, RoundTrip3D) {
  TempDir dir;
  core::PoseGraph3 g;
  const auto traj = testing::MakeTrajectory(6);
  for (std::size_t i = 0; i < traj.size(); ++i) g.vertices[static_cast<int>(i)] = traj[i].pose;
  core::Matrix6d info = core::Matrix6d::Identity() * 100;
  info(0, 3) = info(3, 0) = 2.5;
  for (int i = 0; i + 1 < 6; ++i) {
    g.edges.push_back({i, i + 1, traj[i].pose.Inverse() * traj[i + 1].pose, info});
  }
  g.fixed.insert(0);
  WritePoseGraph3(dir / "g.g2o", g);
  EXPECT_EQ(DetectG2oDimension(dir / "g.g2o"), G2oDimension::k3D);
  const auto back = ReadPoseGraph3(dir / "g.g2o");
  EXPECT_EQ(back.composed_vertices, 0);
  ASSERT_EQ(back.graph.vertices.size(), 6u);
  ASSERT_EQ(back.graph.edges.size(), 5u);
  EXPECT_EQ(back.graph.fixed.count(0), 1u);
  testing::ExpectPoseNear(back.graph.vertices.at(4), g.vertices.at(4), 1e-10, 1e-10);
  EXPECT_LE((back.graph.edges[2].information - info).norm(), 1e-9);
}

TEST(G2o, RoundTrip2DAndComposedVertices) {
  TempDir dir;
  WriteText(dir / "g.g2o",
            "EDGE_SE2 0 1 1 0 0 10 0 0 10 0 100\nEDGE_SE2 1 2 1 0 1.5707963267948966 10 0 0 10 0 "
            "100\nEDGE_SE2 2 3 1 0 0 10 0 0 10 0 100\n");
  EXPECT_EQ(DetectG2oDimension(dir / "g.g2o"), G2oDimension::k2D);
  const auto file = ReadPoseGraph2(dir / "g.g2o");
  EXPECT_EQ(file.composed_vertices, 4);
  EXPECT_NEAR(file.graph.vertices.at(3).x(), 2.0, 1e-12);
  EXPECT_NEAR(file.graph.vertices.at(3).y(), 1.0, 1e-12);
  EXPECT_NEAR(file.graph.edges[0].information(2, 2), 100, 1e-12);
  WritePoseGraph2(dir / "out.g2o", file.graph);
  const auto back = ReadPoseGraph2(dir / "out.g2o");
  EXPECT_EQ(back.composed_vertices, 0);
  EXPECT_NEAR(back.graph.vertices.at(2).theta(), M_PI / 2, 1e-10);
}

void ExpectBad3(const std::string& text, const std::string& what) {
  TempDir dir;
  WriteText(dir / "bad.g2o", text);
  testing::ExpectErrorContaining<DataError>([&] { ReadPoseGraph3(dir / "bad.g2o"); }, what);
}

TEST(G2o, BadInput) {
  ExpectBad3("VERTEX_SE3:QUAT 0 0 0 0 0 0 0\n", "bad.g2o:1: expected 9 fields");
  ExpectBad3("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n",
             "bad.g2o:2: vertex 0 defined twice");
  ExpectBad3("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 0\n", "zero quaternion");
  ExpectBad3("EDGE_SE3:QUAT 0 1 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0\n",
             "expected 31 fields");
  ExpectBad3("EDGE_SE3:QUAT 0 0 0 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n",
             "to itself");
  ExpectBad3("VERTEX_XY 0 1 2\n", "unsupported g2o element 'VERTEX_XY'");
  ExpectBad3("VERTEX_SE2 0 1 2 0\n", "2D element");
  ExpectBad3("VERTEX_SE3:QUAT x 0 0 0 0 0 0 1\n", "not an integer");
  ExpectBad3("VERTEX_SE3:QUAT 0 0 nan 0 0 0 0 1\n", "not finite");
  ExpectBad3("", "empty");
  TempDir dir;
  WriteText(dir / "empty.g2o", "# nothing\n");
  EXPECT_THROW(DetectG2oDimension(dir / "empty.g2o"), DataError);

  // Pose graphs that optimised to NaN or to a wrong result without a word.
  auto bad2 = [&](const std::string& text, const std::string& what) {
    WriteText(dir / "bad2.g2o", text);
    testing::ExpectErrorContaining<DataError>([&] { ReadPoseGraph2(dir / "bad2.g2o"); }, what);
  };
  const std::string vertices = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";
  bad2(vertices + "EDGE_SE2 0 1 1 0 0 0 0 0 0 0 0\n", "bad2.g2o:3: information matrix is zero");
  bad2(vertices + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nFIX 1234\n", "bad2.g2o:4: FIX of vertex 1234");
  bad2(vertices + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 7 1 0 0 1 0 0 1 0 1\n",
       "bad2.g2o:4: edge to vertex 7, which the file does not declare");
  // Indefinite information (xx = yy = 100, xy = 1000) reads, but not for full-information use.
  WriteText(dir / "indef.g2o", vertices + "EDGE_SE2 0 1 1 0 0 100 1000 0 100 0 100\n");
  const auto indefinite = ReadPoseGraph2(dir / "indef.g2o");
  testing::ExpectErrorContaining<DataError>(
      [&] { CheckFullInformation(dir / "indef.g2o", indefinite); },
      "indef.g2o:3: information matrix is not positive semi-definite");
  // A file without vertices still has them composed from its edges; a rank-deficient (but
  // semi-definite) information is fine.
  WriteText(dir / "edges.g2o", "EDGE_SE2 0 1 1 0 0 1 0 0 0 0 1\nFIX 0\n");
  const auto composed = ReadPoseGraph2(dir / "edges.g2o");
  EXPECT_EQ(composed.graph.vertices.size(), 2u);
  CheckFullInformation(dir / "edges.g2o", composed);
}

TEST(G2o, RealBenchmarks) {
  HEADWAY_REQUIRE_DATA(sphere, "g2o/sphere2500.g2o");
  const auto s = ReadPoseGraph3(sphere);
  EXPECT_EQ(s.graph.vertices.size(), 2500u);
  EXPECT_EQ(s.graph.edges.size(), 4949u);
  EXPECT_EQ(s.composed_vertices, 0);
  HEADWAY_REQUIRE_DATA(csail, "g2o/CSAIL.g2o");
  EXPECT_EQ(DetectG2oDimension(csail), G2oDimension::k2D);
  const auto c = ReadPoseGraph2(csail);
  EXPECT_EQ(c.graph.vertices.size(), 1045u);
  EXPECT_EQ(c.composed_vertices, 1045);
}

}  // namespace
}  // namespace headway::io
