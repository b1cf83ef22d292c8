#include "icp.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace headway::odometry::internal {
namespace {

// std::lround for a float whose magnitude fits in an int: half away from zero, inline (the
// library call was a tenth of the loop). The truncation and the fraction are exact in float.
inline int RoundHalfAway(float x) {
  int i = static_cast<int>(x);
  const float fraction = x - static_cast<float>(i);
  if (fraction >= 0.5f) ++i;
  if (fraction <= -0.5f) --i;
  return i;
}

// H += (w J) J^T, entry by entry as Eigen's outer product takes them (the column of w J times an
// entry of J; SSE2 has no fused multiply-add), without its out-of-line call.
inline void AddOuter(Eigen::Matrix<double, 6, 6>& H, double w,
                     const Eigen::Matrix<double, 6, 1>& J) {
  const Eigen::Matrix<double, 6, 1> wJ = w * J;
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 6; ++i) H(i, j) += J(j) * wJ(i);
  }
}

}  // namespace

IcpResult RefineIcp(const DepthMaps* ref_maps, const DepthMaps* cur_maps, const core::Pose3& init,
                    const FeaturePairs& features, const IcpOptions& o, const MotionPrior& prior) {
  const bool use_depth = ref_maps != nullptr && cur_maps != nullptr;
  IcpResult result;
  core::Pose3 T = init;
  static const DepthMaps kEmpty{};
  const DepthMaps& ref = use_depth ? *ref_maps : kEmpty;
  const DepthMaps& cur = use_depth ? *cur_maps : kEmpty;
  const auto& cam = ref.camera;
  const float cos_normal = static_cast<float>(std::cos(o.max_normal_angle * M_PI / 180.0));
  const int iterations = std::max(1, o.iterations);
  core::Matrix6d H_last = core::Matrix6d::Zero();
  double sum_r2 = 0.0;
  int count = 0, count_features = 0;
  // Residuals are in units of their noise (sigma = depth_noise * z^2, at least kMinSigma).
  constexpr double kMinSigma = 0.002;  // metres
  const double huber = o.huber;
  for (int it = 0; it < iterations; ++it) {
    // Correspondence distance shrinks geometrically from max to min over the iterations.
    const double f = iterations > 1 ? static_cast<double>(it) / (iterations - 1) : 1.0;
    const float max_d =
        static_cast<float>(o.max_distance * std::pow(o.min_distance / o.max_distance, f));
    const Eigen::Matrix3f R = T.RotationMatrix().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    double icp_r2 = 0.0;
    sum_r2 = 0.0;
    count = 0;
    count_features = 0;
    for (std::size_t k = 0; k < cur.cloud.size(); ++k) {
      const Eigen::Vector3f q = R * cur.cloud[k] + t;
      if (q.z() <= 0.05f) continue;
      // Beyond +-1e6 pixels the point is outside any image (and the cast stays defined).
      const float uf = cam.fx * q.x() / q.z() + cam.cx, vf = cam.fy * q.y() / q.z() + cam.cy;
      if (!(std::abs(uf) < 1e6f && std::abs(vf) < 1e6f)) continue;
      const int u = RoundHalfAway(uf);
      const int v = RoundHalfAway(vf);
      if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
      const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
      const Surfel& surfel = ref.surfels[i];
      const Eigen::Vector3f& n = surfel.normal;
      if (n.isZero()) continue;
      const Eigen::Vector3f d = q - surfel.vertex;
      // Gate on the point-to-plane distance (plus the depth noise there): on surfaces seen at
      // grazing angles the nearest pixel lies far along the surface, which is no error.
      const float z = surfel.vertex.z();
      const float gate = max_d + 3.0f * static_cast<float>(o.depth_noise) * z * z;
      if (d.squaredNorm() > 16.0f * gate * gate) continue;
      if (std::abs(n.dot(d)) > gate) continue;
      if ((R * cur.cloud_normals[k]).dot(n) < cos_normal) continue;
      const double sigma = std::max(kMinSigma, o.depth_noise * z * z);
      const double r = n.dot(d) / sigma;
      const double w = std::abs(r) < huber ? 1.0 : huber / std::abs(r);
      Eigen::Matrix<double, 6, 1> J;
      J.head<3>() = n.cast<double>() / sigma;
      J.tail<3>() = q.cast<double>().cross(n.cast<double>()) / sigma;
      AddOuter(H, w, J);
      g.noalias() += w * J * r;
      icp_r2 += w * r * r;
      ++count;
    }
    if (use_depth && count < o.min_correspondences) return result;
    // Neighbouring depth points are not independent measurements (their errors are correlated
    // and a corridor's shape repeats itself): the cloud counts as `effective_points` points, so
    // that feature matches keep the directions the depth barely constrains.
    const double scale = count > 0 ? std::min(1.0, o.effective_points / count) : 0.0;
    H *= scale;
    g *= scale;
    sum_r2 = scale * icp_r2;
    // Feature pairs, point to point, whitened by their noise: along the viewing ray the depth
    // noise of both points, across it one pixel of each keypoint.
    for (std::size_t k = 0; k < features.cur.size(); ++k) {
      const Eigen::Vector3d q = T * features.cur[k];
      const Eigen::Vector3d& p = features.ref[k];
      const double z = p.z();
      const double sigma_ray = std::sqrt(2.0) * std::max(kMinSigma, o.depth_noise * z * z);
      const double sigma_across = std::sqrt(2.0) * features.pixel_sigma[k] * z / features.focal;
      const Eigen::Vector3d ray = p.normalized();
      const Eigen::Matrix3d along = ray * ray.transpose();
      const Eigen::Matrix3d whiten =
          along / sigma_ray + (Eigen::Matrix3d::Identity() - along) / sigma_across;
      const Eigen::Vector3d e = whiten * (q - p);
      const double norm = e.norm();
      const double w = norm < huber ? 1.0 : huber / norm;
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>() = whiten;
      J.rightCols<3>() = -whiten * core::Hat(q);
      H.noalias() += w * J.transpose() * J;
      g.noalias() += w * J.transpose() * e;
      sum_r2 += w * e.squaredNorm();
      count_features += 3;
    }
    if (prior.enabled) {
      // e = log(T T_prior^-1); under T <- exp(d) T it moves by d to first order.
      const core::Vector6d e = (T * prior.T_ref_cur.Inverse()).Log();
      H += prior.information;
      g += prior.information * e;
      sum_r2 += e.dot(prior.information * e);
    }
    const Eigen::Matrix<double, 6, 1> delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) return result;
    T = core::Pose3::Exp(delta) * T;
    H_last = H;
    if (delta.norm() < 1e-7) break;
  }
  result.ok = true;
  result.T_ref_cur = T;
  result.correspondences = count;
  // H is already in units of the noise; scale by the residuals' variance factor (chi2 / dof).
  const double effective = use_depth ? std::min<double>(count, o.effective_points) : 0.0;
  const double factor = std::max(1e-3, sum_r2 / std::max(1.0, effective + count_features - 6));
  result.rms = std::sqrt(factor);  // normalised residual, ~1 when the noise model fits
  result.information = H_last / factor;
  return result;
}

}  // namespace headway::odometry::internal
