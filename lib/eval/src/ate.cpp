#include "headway/eval/ate.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

#include "headway/core/association.hpp"
#include "headway/core/options.hpp"

namespace headway::eval {

bool AteOptions::IsValid(std::string* why) const {
  if (!(max_difference > 0)) {
    if (why) *why = "max_difference must be positive";
    return false;
  }
  if (!(scale > 0)) {
    if (why) *why = "scale must be positive";
    return false;
  }
  return true;
}

namespace {

std::vector<double> StampsOf(const core::Trajectory& t) {
  std::vector<double> stamps;
  stamps.reserve(t.size());
  for (const auto& p : t) stamps.push_back(p.stamp);
  return stamps;
}

}  // namespace

AteResult ComputeAte(const core::Trajectory& gt, const core::Trajectory& est,
                     const AteOptions& options) {
  core::RequireValid(options);
  AteResult result;
  result.pairs =
      core::AssociateStamps(StampsOf(gt), StampsOf(est), options.offset, options.max_difference);
  const auto n = static_cast<Eigen::Index>(result.pairs.size());
  if (n < 3) {
    throw std::invalid_argument("only " + std::to_string(n) +
                                " pose pairs within max_difference: too few to align (are the "
                                "files of the same sequence?)");
  }
  Eigen::Matrix3Xd model(3, n), data(3, n);  // model = estimate, data = ground truth
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto [i, j] = result.pairs[static_cast<std::size_t>(k)];
    data.col(k) = gt[i].pose.translation();
    model.col(k) = options.scale * est[j].pose.translation();
  }
  const Eigen::Matrix4d T = Eigen::umeyama(model, data, options.sim3);
  const double s = options.sim3 ? std::cbrt(T.topLeftCorner<3, 3>().determinant()) : 1.0;
  result.alignment.scale = s * options.scale;
  result.alignment.rotation = T.topLeftCorner<3, 3>() / s;
  result.alignment.translation = T.topRightCorner<3, 1>();
  result.errors.resize(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d aligned =
        s * (result.alignment.rotation * model.col(k)) + result.alignment.translation;
    result.errors[static_cast<std::size_t>(k)] = (aligned - data.col(k)).norm();
  }
  result.error = ComputeStats(result.errors);
  return result;
}

}  // namespace headway::eval
