#include "headway/laser/odometry_noise.hpp"

#include <cmath>
#include <random>

namespace headway::laser {

std::vector<core::Pose2> NoisyOdometry(const std::vector<core::Pose2>& reference,
                                       const OdometryNoise& noise) {
  std::vector<core::Pose2> out;
  if (reference.empty()) return out;
  std::mt19937_64 rng(noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  out.push_back(reference.front());
  for (std::size_t k = 1; k < reference.size(); ++k) {
    const core::Pose2 step = reference[k - 1].Inverse() * reference[k];
    const double d = step.translation().norm();
    const Eigen::Vector2d t = step.translation() * (1.0 + noise.scale_error) +
                              noise.translation_noise * d * Eigen::Vector2d(gauss(rng), gauss(rng));
    const double sigma_r =
        noise.rotation_noise * std::abs(step.theta()) + noise.rotation_noise_floor;
    const double theta = step.theta() + noise.heading_drift * d + sigma_r * gauss(rng);
    out.push_back(out.back() * core::Pose2(t.x(), t.y(), theta));
  }
  return out;
}

}  // namespace headway::laser
