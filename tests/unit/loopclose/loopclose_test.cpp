// Loop closing on the simulated roadway: every accepted loop is true (within 20 cm and 3 degrees
// of the ground truth), there are loops on the way back, and optimising with them cuts the ATE.

#include "headway/loopclose/loopclose.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "headway/backend/optimize.hpp"
#include "headway/eval/ate.hpp"
#include "headway/features/extract.hpp"
#include "headway/features/match.hpp"
#include "headway/io/feature_io.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/sim/simulate.hpp"
#include "sim_frames.hpp"
#include "test_helpers.hpp"

namespace headway::loopclose {
namespace {

core::Vocabulary ShippedVocabulary() {
  return io::ReadVocabulary(std::filesystem::path(HEADWAY_SOURCE_DIR) / "datasets" /
                            "vocabulary.hwv");
}

TEST(Vocabulary, TrainsAndRoundTrips) {
  std::mt19937 rng(9);
  std::vector<core::FrameFeatures> frames(20);
  for (auto& f : frames) {
    for (int k = 0; k < 100; ++k) {
      core::Keypoint kp;
      for (auto& b : kp.descriptor) b = static_cast<std::uint8_t>(rng() & 0xff);
      f.keypoints.push_back(kp);
    }
  }
  TrainOptions o;
  o.branching = 4;
  o.levels = 3;
  const core::Vocabulary v = TrainVocabulary(frames, o);
  EXPECT_LE(v.words(), 64u);
  EXPECT_GT(v.words(), 16u);
  const auto a = v.Transform(frames[0].keypoints);
  // Words in increasing order, once each, weighted by count x idf and L1-normalised.
  std::map<std::int32_t, double> expected;
  double total = 0.0;
  for (const auto& kp : frames[0].keypoints) {
    const std::int32_t w = v.WordOf(kp.descriptor);
    expected[w] += v.idf[static_cast<std::size_t>(w)];
    total += v.idf[static_cast<std::size_t>(w)];
  }
  ASSERT_EQ(a.size(), expected.size());
  auto e = expected.begin();
  for (std::size_t k = 0; k < a.size(); ++k, ++e) {
    EXPECT_EQ(a[k].first, e->first);
    EXPECT_NEAR(a[k].second, e->second / total, 1e-6);
  }
  EXPECT_NEAR(core::BowScore(a, a), 1.0, 1e-6);
  EXPECT_NEAR(core::BowScore(a, {}), 0.0, 1e-12);
  EXPECT_LT(core::BowScore(a, v.Transform(frames[1].keypoints)), 0.9);
  testing::TempDir dir;
  io::WriteVocabulary(dir / "v.hwv", v);
  const auto back = io::ReadVocabulary(dir / "v.hwv");
  EXPECT_EQ(back.nodes.size(), v.nodes.size());
  EXPECT_EQ(back.WordOf(frames[3].keypoints[7].descriptor),
            v.WordOf(frames[3].keypoints[7].descriptor));
  testing::WriteText(dir / "bad.hwv", "HWVOCB");
  EXPECT_THROW(io::ReadVocabulary(dir / "bad.hwv"), std::exception);
}

// On the `small` roadway rendered into memory (no files).
TEST(Loopclose, TrueLoopsOnTheWayBackAndABetterTrajectory) {
  const testing::SimulatedFrames sim = testing::RenderInMemory(sim::Preset("small"));
  const core::CameraConfig& camera = sim.recording.camera;
  const auto frames = features::ExtractFeatures(sim.frames, camera.intrinsics).frames;
  // The chain of keyframes alone (no window refinement): what the loops must mend is the drift
  // of registration from keyframe to keyframe (the window's own gain is odometry_test's).
  odometry::OdometryOptions chain;
  chain.window.keyframes = 0;
  const auto odo =
      odometry::RunOdometry(sim.frames, camera, frames, features::MatchSequence(frames), chain);
  const LoopResult loops = DetectLoops(sim.frames, camera.intrinsics, frames, odo.keyframes,
                                       odo.graph, ShippedVocabulary());
  ASSERT_GE(loops.loops.size(), 5u);
  // Each loop's score is core::BowScore of the two keyframes' words to the bit (the inverted
  // file adds the same terms in the same order), and the loops do not depend on how many
  // threads verify them.
  const core::Vocabulary vocabulary = ShippedVocabulary();
  for (const auto& l : loops.loops) {
    EXPECT_EQ(
        l.score,
        core::BowScore(vocabulary.Transform(frames[static_cast<std::size_t>(l.to)].keypoints),
                       vocabulary.Transform(frames[static_cast<std::size_t>(l.from)].keypoints)));
  }
  LoopOptions one_thread;
  one_thread.threads = 1;
  const LoopResult serial = DetectLoops(sim.frames, camera.intrinsics, frames, odo.keyframes,
                                        odo.graph, vocabulary, one_thread);
  EXPECT_EQ(serial.candidates, loops.candidates);
  ASSERT_EQ(serial.loops.size(), loops.loops.size());
  for (std::size_t k = 0; k < loops.loops.size(); ++k) {
    EXPECT_EQ(serial.loops[k].from, loops.loops[k].from);
    EXPECT_EQ(serial.loops[k].to, loops.loops[k].to);
    EXPECT_EQ(serial.loops[k].inliers, loops.loops[k].inliers);
    EXPECT_TRUE(serial.loops[k].T_from_to.Matrix() == loops.loops[k].T_from_to.Matrix());
  }
  const auto& gt = sim.recording.groundtruth;
  for (const auto& l : loops.loops) {
    const core::Pose3 truth = gt[static_cast<std::size_t>(l.from)].pose.Inverse() *
                              gt[static_cast<std::size_t>(l.to)].pose;
    const core::Pose3 error = truth.Inverse() * l.T_from_to;
    // A false loop joins different places (metres off); a true one may be a little imprecise
    // (the worst measured: 12 cm on `small`, 19 cm on `roadway`).
    EXPECT_LT(error.translation().norm(), 0.2) << l.from << " -> " << l.to;
    EXPECT_LT(error.Angle(), 3.0 * M_PI / 180) << l.from << " -> " << l.to;
  }
  core::PoseGraph3 graph = odo.graph;
  for (const auto& l : loops.loops)
    graph.edges.push_back({l.from, l.to, l.T_from_to, l.information});
  const auto optimised = backend::OptimizePoseGraph(graph).graph;
  core::Trajectory before, after;
  for (const auto& k : odo.keyframes) {
    before.Add(k.stamp, odo.graph.vertices.at(static_cast<int>(k.frame)));
    after.Add(k.stamp, optimised.vertices.at(static_cast<int>(k.frame)));
  }
  const double ate_before = eval::ComputeAte(gt, before).error.rmse;
  const double ate_after = eval::ComputeAte(gt, after).error.rmse;
  // The odometry holds `small` to ~3 cm already: the loops halve that and end under 2 cm.
  EXPECT_LT(ate_after * 2.0, ate_before) << ate_before << " -> " << ate_after;
  EXPECT_LT(ate_after, 0.02);

  // 10 % false loops injected (random keyframe pairs, a metre or two off, as confident as the
  // true loops): with the Cauchy loss on loops the ATE stays within 1.2 x of the clean result.
  backend::OptimizeOptions robust;
  robust.loop_loss = backend::Loss::kCauchy;
  auto ate_of = [&](const core::PoseGraph3& g) {
    const auto opt = backend::OptimizePoseGraph(g, robust).graph;
    core::Trajectory t;
    for (const auto& k : odo.keyframes) t.Add(k.stamp, opt.vertices.at(static_cast<int>(k.frame)));
    return eval::ComputeAte(gt, t).error.rmse;
  };
  const double clean = ate_of(graph);
  core::PoseGraph3 corrupted = graph;
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, odo.keyframes.size() - 1);
  std::uniform_real_distribution<double> off(1.0, 2.0);
  const std::size_t n_false = (loops.loops.size() + 9) / 10;
  for (std::size_t k = 0; k < n_false;) {
    const auto a = pick(rng), b = pick(rng);
    if (a + 5 > b) continue;
    corrupted.edges.push_back(
        {static_cast<int>(odo.keyframes[a].frame), static_cast<int>(odo.keyframes[b].frame),
         core::Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(off(rng), 0, 0)),
         loops.loops.back().information});
    ++k;
  }
  EXPECT_LT(ate_of(corrupted), 1.2 * clean + 0.002) << "clean " << clean;
}

}  // namespace
}  // namespace headway::loopclose
