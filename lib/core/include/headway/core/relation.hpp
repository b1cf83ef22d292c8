#pragma once
// A reference relation of the Kuemmerle et al. 2009 metric: the pose at t2 in the frame of the
// pose at t1.

#include "headway/core/pose.hpp"

namespace headway::core {

struct Relation {
  double t1 = 0.0;  // seconds
  double t2 = 0.0;  // seconds
  Pose3 T_1_2;
};

}  // namespace headway::core
