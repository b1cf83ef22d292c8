#include "headway/eval/relations.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace headway::eval {
RelationResult EvaluateRelations(const core::Trajectory& est, const std::vector<Relation>& rels,
                                 const RelationOptions& options) {
  RelationResult result;
  std::vector<double> trans, rot;
  auto pose_at = [&](double t) -> const core::Pose3* {
    const auto i = est.Nearest(t);
    if (!i || std::abs(est[*i].stamp - t) > options.max_difference) return nullptr;
    return &est[*i].pose;
  };
  for (const auto& r : rels) {
    const core::Pose3* p1 = pose_at(r.t1);
    const core::Pose3* p2 = pose_at(r.t2);
    if (!p1 || !p2) {
      ++result.skipped;
      continue;
    }
    const core::Pose3 error = r.T_1_2.Inverse() * (p1->Inverse() * *p2);
    trans.push_back(error.translation().norm());
    rot.push_back(error.Angle() * 180.0 / M_PI);
  }
  if (trans.empty()) {
    throw std::invalid_argument(
        "no relation has estimate poses within max_difference of both "
        "stamps");
  }
  result.translation = ComputeStats(trans);
  result.rotation_deg = ComputeStats(rot);
  return result;
}

std::vector<Relation> MakeRelations(const core::Trajectory& ref,
                                    const MakeRelationsOptions& options) {
  std::vector<Relation> relations;
  auto add = [&](std::size_t i, std::size_t j) {
    relations.push_back({ref[i].stamp, ref[j].stamp, ref[i].pose.Inverse() * ref[j].pose});
  };
  if (options.consecutive) {
    for (std::size_t i = 1; i < ref.size(); ++i) add(i - 1, i);
  }
  if (ref.size() < 2) return relations;
  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, ref.size() - 1);
  const std::size_t wanted = options.random_pairs > 0 ? options.random_pairs : ref.size();
  std::size_t made = 0;
  // Rejection sampling with a bounded number of draws.
  for (std::size_t draw = 0; made < wanted && draw < 50 * wanted; ++draw) {
    std::size_t i = pick(rng), j = pick(rng);
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    if ((ref[i].pose.translation() - ref[j].pose.translation()).norm() > options.max_distance) {
      continue;
    }
    add(i, j);
    ++made;
  }
  return relations;
}

}  // namespace headway::eval
