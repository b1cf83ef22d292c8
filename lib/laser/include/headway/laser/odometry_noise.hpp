#pragma once
// Wheel odometry derived from reference poses with seeded errors, for benchmarking laser SLAM on
// corrected logs (whose own odometry fields equal the reference): a scale error, a heading drift
// per metre and white noise on every step.

#include <cstdint>
#include <vector>

#include "headway/core/pose.hpp"

namespace headway::laser {

struct OdometryNoise {
  double scale_error = 0.05;            // odometry distance = true distance x (1 + scale_error)
  double heading_drift = 0.026;         // radians per metre travelled (1.5 deg/m), a bias
  double translation_noise = 0.02;      // white, standard deviation as a fraction of the step
  double rotation_noise = 0.02;         // white, fraction of the step's rotation ...
  double rotation_noise_floor = 0.002;  // ... plus this many radians per step
  std::uint64_t seed = 1;
};

// Odometry poses (starting at reference[0]) whose steps are the reference's with those errors.
std::vector<core::Pose2> NoisyOdometry(const std::vector<core::Pose2>& reference,
                                       const OdometryNoise& noise);

}  // namespace headway::laser
