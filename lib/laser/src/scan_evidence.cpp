#include "scan_evidence.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "local_trajectory.hpp"
#include "scan_matching.hpp"

namespace headway::laser::internal {

std::vector<Eigen::Vector2d> KeepReturnsWithNormals(std::vector<Eigen::Vector2d>* points,
                                                    double beam_increment,
                                                    const FrontEndOptions& fe) {
  std::vector<double> rms;
  const std::vector<Eigen::Vector2d> all =
      ScanNormals(*points, beam_increment, fe.max_incidence * M_PI / 180.0, &rms);
  auto has_normal = [&](std::size_t i) { return all[i].x() != 0.0 || all[i].y() != 0.0; };
  // The scan's median line fit is the laser's own noise as this scan's surfaces show it.
  double limit = std::numeric_limits<double>::infinity();
  if (fe.normal_fit_ratio > 0.0) {
    std::vector<double> fits;
    for (std::size_t i = 0; i < points->size(); ++i) {
      if (has_normal(i)) fits.push_back(rms[i]);
    }
    if (!fits.empty()) {
      const auto middle = fits.begin() + static_cast<std::ptrdiff_t>(fits.size() / 2);
      std::nth_element(fits.begin(), middle, fits.end());
      limit = fe.normal_fit_ratio * *middle;
    }
  }
  std::vector<Eigen::Vector2d> normals;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points->size(); ++i) {
    if (!has_normal(i)) continue;
    (*points)[kept++] = (*points)[i];
    normals.push_back(rms[i] <= limit ? all[i] : Eigen::Vector2d::Zero());
  }
  points->resize(kept);
  return normals;
}

double WeakestDirectionReturns(const std::vector<Eigen::Vector2d>& normals,
                               double effective_points) {
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  std::size_t count = 0;
  for (const Eigen::Vector2d& n : normals) {
    if (n.x() == 0.0 && n.y() == 0.0) continue;
    H += n * n.transpose();
    ++count;
  }
  if (count == 0) return 0.0;
  H *= std::min(1.0, effective_points / static_cast<double>(count));
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(H, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

GeometryCensus CountDegenerateScans(const std::vector<core::LaserScan>& scans, const SlamOptions& o,
                                    int threads) {
  std::atomic<std::size_t> next{0}, degenerate{0};
  auto work = [&]() {
    for (std::size_t k; (k = next++) < scans.size();) {
      std::vector<Eigen::Vector2d> points = MatchPoints(scans[k], o);
      const std::vector<Eigen::Vector2d> normals =
          KeepReturnsWithNormals(&points, scans[k].angle_increment, o.front_end);
      if (WeakestDirectionReturns(normals, o.front_end.effective_points) < 1.0) ++degenerate;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return {scans.size(), degenerate.load()};
}

}  // namespace headway::laser::internal
