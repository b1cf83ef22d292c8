#pragma once
// The relation metric of Kuemmerle et al. 2009 ("On measuring the accuracy of SLAM algorithms"):
// errors of relative poses between pairs of timestamps, against reference relations.

#include <cstdint>
#include <string>
#include <vector>

#include "headway/core/relation.hpp"
#include "headway/core/trajectory.hpp"
#include "headway/eval/stats.hpp"

namespace headway::eval {

using core::Relation;

struct RelationOptions {
  double max_difference = 0.02;  // seconds between a relation's stamp and the nearest pose
};

struct RelationResult {
  ErrorStats translation;   // metres, |t(dP_ref^-1 dP_est)|
  ErrorStats rotation_deg;  // degrees, angle(dP_ref^-1 dP_est)
  std::size_t skipped = 0;  // relations whose stamps had no estimate pose close enough
};

// Throws std::invalid_argument when no relation can be evaluated.
RelationResult EvaluateRelations(const core::Trajectory& estimate,
                                 const std::vector<Relation>& relations,
                                 const RelationOptions& options = {});

struct MakeRelationsOptions {
  bool consecutive = true;       // one relation per consecutive pair of poses
  std::size_t random_pairs = 0;  // plus this many random pairs (0: as many as poses)
  double max_distance = 10.0;    // metres between the two poses of a random pair
  std::uint64_t seed = 42;
};

// Relations sampled from a reference trajectory, deterministic for a seed.
std::vector<Relation> MakeRelations(const core::Trajectory& reference,
                                    const MakeRelationsOptions& options = {});

}  // namespace headway::eval
