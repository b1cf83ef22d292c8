#include "headway/backend/control_fit.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

namespace headway::backend {

ControlFit FitControlPoints(const std::vector<Eigen::Vector3d>& map,
                            const std::vector<Eigen::Vector3d>& mine) {
  if (map.size() != mine.size() || map.size() < 3) {
    throw std::invalid_argument("control points: at least three map/mine pairs are needed");
  }
  Eigen::Matrix3Xd a(3, static_cast<Eigen::Index>(map.size())), b(3, a.cols());
  for (std::size_t i = 0; i < map.size(); ++i) {
    a.col(static_cast<Eigen::Index>(i)) = map[i];
    b.col(static_cast<Eigen::Index>(i)) = mine[i];
  }
  const Eigen::Matrix3Xd centred = a.colwise() - a.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred, Eigen::ComputeThinU);
  if (svd.singularValues()(1) < 1e-6 * std::max(1.0, svd.singularValues()(0))) {
    throw std::invalid_argument("control points lie on one line: the rotation is undetermined");
  }
  ControlFit fit;
  fit.T_mine_map = core::Pose3::FromMatrix(Eigen::umeyama(a, b, false));
  double sum = 0.0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    const double e = (fit.T_mine_map * map[i] - mine[i]).norm();
    sum += e * e;
    fit.max = std::max(fit.max, e);
  }
  fit.rms = std::sqrt(sum / static_cast<double>(map.size()));
  return fit;
}

}  // namespace headway::backend
