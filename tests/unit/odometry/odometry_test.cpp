#include <gtest/gtest.h>

#include <random>

#include "../../../lib/odometry/src/ransac.hpp"
#include "headway/eval/ate.hpp"
#include "headway/eval/drift.hpp"
#include "headway/features/extract.hpp"
#include "headway/features/match.hpp"
#include "headway/odometry/rgbd_odometry.hpp"
#include "headway/sim/simulate.hpp"
#include "sim_frames.hpp"
#include "test_helpers.hpp"

namespace headway::odometry {
namespace {

TEST(Ransac, RecoversAMotionAmongOutliersAndIsSeeded) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5), z(1.0, 4.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  const core::Pose3 T(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
      Eigen::Vector3d(0.03, -0.01, 0.05));
  std::vector<Eigen::Vector3d> ref, cur;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), z(rng));
    cur.push_back(p);
    ref.push_back(T * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  for (int i = 0; i < 120; ++i) ref[static_cast<std::size_t>(i)] += Eigen::Vector3d(0.3, 0.2, -0.4);
  RansacOptions o;
  const auto a = internal::EstimateRigidRansac(ref, cur, o, 525.0, 7);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(static_cast<double>(a.inliers.size()), 180.0, 5.0);
  testing::ExpectPoseNear(a.T_ref_cur, T, 2e-3, 2e-3);
  const auto b = internal::EstimateRigidRansac(ref, cur, o, 525.0, 7);
  EXPECT_EQ(a.inliers, b.inliers);
  // Too few correspondences: no estimate rather than a guess.
  ref.resize(10);
  cur.resize(10);
  EXPECT_FALSE(internal::EstimateRigidRansac(ref, cur, o, 525.0, 7).ok);
}

TEST(Kabsch, WeightedAndReflectionFree) {
  const core::Pose3 T(Eigen::Quaterniond(Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ())),
                      Eigen::Vector3d(1, 2, 3));
  // Planar points: the SVD could return a reflection without the determinant fix.
  std::vector<Eigen::Vector3d> cur{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}, {0.5, 0.2, 1}};
  std::vector<Eigen::Vector3d> ref;
  for (const auto& p : cur) ref.push_back(T * p);
  const core::Pose3 R = internal::WeightedKabsch(ref, cur, {1, 2, 3, 4, 5});
  testing::ExpectPoseNear(R, T, 1e-9, 1e-9);
  EXPECT_GT(R.RotationMatrix().determinant(), 0.0);
}

// The whole front end on a simulated recording held in memory (no files); drift per distance
// as a regression bound. With `without_window`, also the ATE with the window refinement off and
// with it on.
void RunSimulated(const std::string& preset, double max_drift_pct, std::size_t* lost,
                  double* without_window = nullptr, double* with_window = nullptr) {
  const testing::SimulatedFrames sim = testing::RenderInMemory(sim::Preset(preset));
  const core::Trajectory& truth = sim.recording.groundtruth;
  const core::CameraConfig& camera = sim.recording.camera;
  const auto frames = features::ExtractFeatures(sim.frames, camera.intrinsics).frames;
  const auto matches = features::MatchSequence(frames);
  const OdometryResult r = RunOdometry(sim.frames, camera, frames, matches);
  if (without_window) {
    OdometryOptions chain;
    chain.window.keyframes = 0;
    const OdometryResult c = RunOdometry(sim.frames, camera, frames, matches, chain);
    *without_window = eval::ComputeAte(truth, c.trajectory).error.rmse;
    *with_window = eval::ComputeAte(truth, r.trajectory).error.rmse;
    EXPECT_EQ(c.window_pairs, 0u);
    EXPECT_GT(r.window_edges, r.keyframes.size() / 2) << "most keyframes get an extra edge";
    EXPECT_LE(r.window_edges, r.window_pairs);
    // The graph's edges carry the refined relative poses of its vertices.
    for (const core::Edge3& e : r.graph.edges) {
      testing::ExpectPoseNear(e.T_from_to,
                              r.graph.vertices.at(e.from).Inverse() * r.graph.vertices.at(e.to),
                              1e-9, 1e-9);
    }
  }
  ASSERT_EQ(r.trajectory.size(), sim.frames.size());
  EXPECT_GT(r.keyframes.size(), 10u);
  EXPECT_EQ(r.graph.edges.size() + 1, r.keyframes.size());
  const auto ate = eval::ComputeAte(truth, r.trajectory);
  eval::DriftOptions d;
  d.lengths = {5.0};
  const auto drift = eval::ComputeDrift(truth, r.trajectory, ate.pairs, d);
  ASSERT_EQ(drift.size(), 1u);
  EXPECT_LT(drift[0].trans_pct, max_drift_pct) << preset << ": ATE " << ate.error.rmse;
  *lost = r.lost_frames;
}

// small: the target, 1 % of the distance (measured 0.59 % over 5 m, 0.91 % without the
// window); dark: a regression bound (measured 2.7 %, 4.3 % without the window).
// odometry.window: on the same roadway the window of keyframes is closer to the truth than the
// chain alone (measured: ATE 3.2 -> 1.9 cm, seed 1 of the preset's noise).
TEST(Odometry, SimulatedSmallRoadway) {
  std::size_t lost = 0;
  double chain = 0.0, window = 0.0;
  RunSimulated("small", 1.0, &lost, &chain, &window);
  EXPECT_EQ(lost, 0u);
  EXPECT_LT(window, 0.8 * chain) << "chain " << chain << " m, window " << window << " m";
}

TEST(Odometry, SimulatedDarkRoadwayCompletes) {
  std::size_t lost = 0;
  RunSimulated("dark", 6.0, &lost);
  EXPECT_LE(lost, 10u);
}

}  // namespace
}  // namespace headway::odometry
