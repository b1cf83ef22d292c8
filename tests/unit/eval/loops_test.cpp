#include "headway/eval/loops.hpp"

#include <gtest/gtest.h>

namespace headway::eval {
namespace {

// Out 20 m along Y and back on the same line, facing forward both ways (a camera that reverses):
// one pose a second, 1 m apart.
core::Trajectory OutAndBack() {
  core::Trajectory gt;
  for (int i = 0; i <= 40; ++i) {
    const double y = i <= 20 ? i : 40 - i;
    gt.Add(i, core::Pose3(Eigen::Quaterniond::Identity(), {0, y, 0}));
  }
  return gt;
}

TEST(Loops, PrecisionAndRecallAgainstTheTruth) {
  const core::Trajectory gt = OutAndBack();
  std::vector<double> keyframes;
  for (int i = 0; i <= 40; ++i) keyframes.push_back(i);
  auto relative = [&](int a, int b) { return gt[a].pose.Inverse() * gt[b].pose; };
  std::vector<LoopClaim> loops;
  loops.push_back({10, 30, relative(10, 30)});  // exact
  core::Pose3 off = relative(5, 35);
  off = off * core::Pose3(Eigen::Quaterniond::Identity(), {0.1, 0, 0});  // 10 cm off: still true
  loops.push_back({5, 35, off});
  loops.push_back({2, 36, relative(4, 36)});    // claims 2 and 36 are where 4 and 36 are: false
  loops.push_back({100, 36, relative(4, 36)});  // a stamp with no ground truth
  const LoopEvaluation r = EvaluateLoops(gt, keyframes, loops);
  EXPECT_EQ(r.loops, 4u);
  EXPECT_EQ(r.true_loops, 2u);
  EXPECT_EQ(r.false_loops, 1u);
  EXPECT_EQ(r.unmatched, 1u);
  EXPECT_NEAR(r.precision, 2.0 / 3.0, 1e-12);
  // Keyframe j >= 20 revisits 40 - j when 2 j - 40 >= 10 s later: j = 25 .. 40 (16 keyframes).
  EXPECT_EQ(r.revisits, 16u);
  EXPECT_EQ(r.recalled, 2u);  // 30 and 35; 36's loop is false
  EXPECT_NEAR(r.recall, 2.0 / 16.0, 1e-12);
  EXPECT_NEAR(r.translation_error.max, 0.1, 1e-9);
  EXPECT_THROW(EvaluateLoops(gt, {500.0}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace headway::eval
