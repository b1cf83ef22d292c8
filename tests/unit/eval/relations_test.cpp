#include "headway/eval/relations.hpp"

#include <gtest/gtest.h>

#include "test_helpers.hpp"

namespace headway::eval {
namespace {

TEST(Relations, ReferenceAgainstItselfIsExact) {
  const auto ref = testing::MakeTrajectory(200, 5.0);
  MakeRelationsOptions options;
  options.random_pairs = 100;
  options.max_distance = 2.0;
  const auto relations = MakeRelations(ref, options);
  EXPECT_EQ(relations.size(), 199u + 100u);
  for (const auto& r : relations) {
    const auto i = *ref.Nearest(r.t1), j = *ref.Nearest(r.t2);
    EXPECT_LE((ref[i].pose.translation() - ref[j].pose.translation()).norm(), 2.0 + 1e-9);
  }
  const RelationResult result = EvaluateRelations(ref, relations);
  EXPECT_EQ(result.translation.count, relations.size());
  EXPECT_LT(result.translation.mean, 1e-9);
  EXPECT_LT(result.rotation_deg.mean, 1e-6);
  // Same seed, same relations.
  const auto again = MakeRelations(ref, options);
  EXPECT_EQ(again.back().t1, relations.back().t1);
}

TEST(Relations, KnownPerturbation) {
  // Estimate = reference with every relative step stretched by 10 %: consecutive relations of
  // 0.1 m steps then have 1 cm translational error each.
  core::Trajectory ref, est;
  for (int i = 0; i < 20; ++i) {
    ref.Add(i, core::Pose3(Eigen::Quaterniond::Identity(), {0.1 * i, 0, 0}));
    est.Add(i, core::Pose3(Eigen::Quaterniond::Identity(), {0.11 * i, 0, 0}));
  }
  MakeRelationsOptions options;
  options.random_pairs = 0;
  options.max_distance = 0.0;  // random pairs all rejected: consecutive ones only
  const auto relations = MakeRelations(ref, options);
  const RelationResult r = EvaluateRelations(est, relations);
  EXPECT_NEAR(r.translation.mean, 0.01, 1e-9);
  EXPECT_NEAR(r.translation.std, 0.0, 1e-9);
  // Stamps without an estimate pose are skipped and counted.
  std::vector<Relation> far{{1000.0, 1001.0, core::Pose3()}};
  far.insert(far.end(), relations.begin(), relations.end());
  EXPECT_EQ(EvaluateRelations(est, far).skipped, 1u);
}

}  // namespace
}  // namespace headway::eval
