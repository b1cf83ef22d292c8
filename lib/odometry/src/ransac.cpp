#include "ransac.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <random>

namespace headway::odometry::internal {

core::Pose3 Kabsch(const std::vector<Eigen::Vector3d>& ref,
                   const std::vector<Eigen::Vector3d>& cur) {
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(cur.size())), dst(3, src.cols());
  for (std::size_t i = 0; i < cur.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = cur[i];
    dst.col(static_cast<Eigen::Index>(i)) = ref[i];
  }
  return core::Pose3::FromMatrix(Eigen::umeyama(src, dst, false));
}

core::Pose3 WeightedKabsch(const std::vector<Eigen::Vector3d>& ref,
                           const std::vector<Eigen::Vector3d>& cur,
                           const std::vector<double>& weights) {
  double total = 0.0;
  Eigen::Vector3d mr = Eigen::Vector3d::Zero(), mc = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < ref.size(); ++i) {
    total += weights[i];
    mr += weights[i] * ref[i];
    mc += weights[i] * cur[i];
  }
  mr /= total;
  mc /= total;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < ref.size(); ++i) {
    C += weights[i] * (ref[i] - mr) * (cur[i] - mc).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;  // reflection
  const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
  return core::Pose3(R, mr - R * mc);
}

namespace {

// An inlier agrees in 3D within the depth-dependent threshold and, in the reference image,
// within the reprojection threshold: depth noise alone would let near-miss matches of a
// repetitive texture (mesh, bolts) pass at a few metres.
std::vector<int> Inliers(const std::vector<Eigen::Vector3d>& ref,
                         const std::vector<Eigen::Vector3d>& cur, const core::Pose3& T,
                         const RansacOptions& o, double focal) {
  std::vector<int> inliers;
  const double max_px2 = o.reprojection_threshold * o.reprojection_threshold;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double z = ref[i].z();
    const double tau = o.threshold + o.threshold_per_m2 * z * z;
    const Eigen::Vector3d q = T * cur[i];
    if ((q - ref[i]).squaredNorm() >= tau * tau || q.z() <= 0) continue;
    const double du = focal * (q.x() / q.z() - ref[i].x() / z);
    const double dv = focal * (q.y() / q.z() - ref[i].y() / z);
    if (du * du + dv * dv < max_px2) inliers.push_back(static_cast<int>(i));
  }
  return inliers;
}

}  // namespace

RansacResult EstimateRigidRansac(const std::vector<Eigen::Vector3d>& ref,
                                 const std::vector<Eigen::Vector3d>& cur, const RansacOptions& o,
                                 double focal, std::uint64_t seed) {
  RansacResult best;
  const int n = static_cast<int>(ref.size());
  if (n < std::max(3, o.min_inliers)) return best;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  int needed = o.max_iterations;
  std::vector<Eigen::Vector3d> sr(3), sc(3);
  for (int it = 0; it < needed && it < o.max_iterations; ++it) {
    best.iterations = it + 1;
    const int a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    sr = {ref[a], ref[b], ref[c]};
    sc = {cur[a], cur[b], cur[c]};
    // Degenerate (nearly collinear) samples give no rotation.
    if ((sr[1] - sr[0]).cross(sr[2] - sr[0]).norm() < 1e-4) continue;
    // Rigid motion preserves distances: reject samples that cannot be consistent.
    bool consistent = true;
    for (int i = 0; i < 3 && consistent; ++i) {
      const int j = (i + 1) % 3;
      const double dr = (sr[i] - sr[j]).norm(), dc = (sc[i] - sc[j]).norm();
      consistent =
          std::abs(dr - dc) < 2.0 * (o.threshold + o.threshold_per_m2 * sr[i].z() * sr[i].z());
    }
    if (!consistent) continue;
    const core::Pose3 T = Kabsch(sr, sc);
    std::vector<int> inliers = Inliers(ref, cur, T, o, focal);
    if (inliers.size() > best.inliers.size()) {
      best.inliers = std::move(inliers);
      best.T_ref_cur = T;
      const double w = static_cast<double>(best.inliers.size()) / n;
      const double fail = 1.0 - w * w * w;
      needed = fail <= 1e-12
                   ? 0
                   : static_cast<int>(std::ceil(std::log(1.0 - o.confidence) / std::log(fail)));
    }
  }
  if (static_cast<int>(best.inliers.size()) < o.min_inliers) return RansacResult{};
  // Refit on all inliers, then once more on the refit's inliers; each point weighted by the
  // inverse variance of its depth (sigma grows with z^2).
  for (int round = 0; round < 2; ++round) {
    std::vector<Eigen::Vector3d> r, c;
    std::vector<double> w;
    for (int i : best.inliers) {
      r.push_back(ref[static_cast<std::size_t>(i)]);
      c.push_back(cur[static_cast<std::size_t>(i)]);
      const double z = std::max(0.3, 0.5 * (r.back().z() + c.back().z()));
      w.push_back(1.0 / (z * z * z * z));
    }
    best.T_ref_cur = WeightedKabsch(r, c, w);
    std::vector<int> again = Inliers(ref, cur, best.T_ref_cur, o, focal);
    if (static_cast<int>(again.size()) < o.min_inliers) break;
    best.inliers = std::move(again);
  }
  best.ok = static_cast<int>(best.inliers.size()) >= o.min_inliers;
  return best;
}

}  // namespace headway::odometry::internal
