// headway's ATE and RPE against the outputs of TUM's own evaluate_ate.py and evaluate_rpe.py
// (../shared/data/tum/reference_eval, options in its README.txt). The scripts print 6 decimals,
// so values must agree to rounding (well inside the 1e-4 m the project promises).

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "headway/eval/ate.hpp"
#include "headway/eval/rpe.hpp"
#include "headway/io/trajectory_io.hpp"
#include "test_helpers.hpp"

namespace headway::eval {
namespace {

constexpr double kPrinted = 1.5e-6;  // half a unit of the 6th decimal, plus float slack

std::map<std::string, double> ReadOut(const std::filesystem::path& file) {
  std::map<std::string, double> values;
  std::ifstream in(file);
  std::string key;
  double value;
  std::string unit;
  while (in >> key >> value >> unit) values[key] = value;
  return values;
}

void ExpectStats(const std::map<std::string, double>& ref, const std::string& prefix,
                 const ErrorStats& s) {
  EXPECT_NEAR(s.rmse, ref.at(prefix + ".rmse"), kPrinted) << prefix;
  EXPECT_NEAR(s.mean, ref.at(prefix + ".mean"), kPrinted) << prefix;
  EXPECT_NEAR(s.median, ref.at(prefix + ".median"), kPrinted) << prefix;
  EXPECT_NEAR(s.std, ref.at(prefix + ".std"), kPrinted) << prefix;
  EXPECT_NEAR(s.min, ref.at(prefix + ".min"), kPrinted) << prefix;
  EXPECT_NEAR(s.max, ref.at(prefix + ".max"), kPrinted) << prefix;
  EXPECT_EQ(static_cast<double>(s.count), ref.at("compared_pose_pairs")) << prefix;
}

struct Case {
  std::string name, gt, est, ate_out, rpe_out;
  DeltaUnit unit;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class ReferenceEval : public ::testing::TestWithParam<Case> {};

TEST_P(ReferenceEval, MatchesTumTools) {
  HEADWAY_REQUIRE_DATA(dir, "tum/reference_eval");
  const Case& c = GetParam();
  const auto gt = io::ReadTumTrajectory(dir / c.gt);
  const auto est = io::ReadTumTrajectory(dir / c.est);
  if (!c.ate_out.empty()) {
    ExpectStats(ReadOut(dir / c.ate_out), "absolute_translational_error",
                ComputeAte(gt, est).error);
  }
  RpeOptions options;
  options.delta = 1.0;
  options.unit = c.unit;
  const RpeResult rpe = ComputeRpe(gt, est, options);
  const auto ref = ReadOut(dir / c.rpe_out);
  ExpectStats(ref, "translational_error", rpe.translation);
  ExpectStats(ref, "rotational_error", rpe.rotation_deg);
  EXPECT_NEAR(rpe.gt_translation.rmse, ref.at("translational_relative_pose_gt.rmse"), kPrinted);
}

INSTANTIATE_TEST_SUITE_P(
    TumOutputs, ReferenceEval,
    ::testing::Values(
        Case{"fr1desk_frames", "../rgbd_dataset_freiburg1_desk_excerpt9/groundtruth.txt",
             "est_fr1desk_noisy.txt", "ate_fr1desk_noisy.out", "rpe_f1_fr1desk_noisy.out",
             DeltaUnit::kFrames},
        Case{"fr1desk_seconds", "../rgbd_dataset_freiburg1_desk_excerpt9/groundtruth.txt",
             "est_fr1desk_noisy.txt", "", "rpe_s1_fr1desk_noisy.out", DeltaUnit::kSeconds},
        Case{"7scenes_open3d", "../../rgbd/7scenes_0000_0599/groundtruth.txt",
             "est_7scenes_0000_0599_open3d.txt", "ate_7scenes_open3d.out",
             "rpe_f1_7scenes_open3d.out", DeltaUnit::kFrames}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace
}  // namespace headway::eval
