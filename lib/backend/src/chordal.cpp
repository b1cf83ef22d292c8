#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <map>
#include <vector>

#include "headway/backend/optimize.hpp"
#include "weights.hpp"

namespace headway::backend {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Solves min sum |A X - B|^2 column by column (normal equations, one sparse LDL^T for all of
// B's columns); a tiny ridge keeps vertices no edge reaches at their value.
Eigen::MatrixXd SolveNormal(const Triplets& a, const Eigen::MatrixXd& B, int cols) {
  Eigen::SparseMatrix<double> A(static_cast<int>(B.rows()), cols);
  A.setFromTriplets(a.begin(), a.end());
  Eigen::SparseMatrix<double> N = A.transpose() * A;
  Eigen::SparseMatrix<double> ridge(cols, cols);
  ridge.setIdentity();
  N += 1e-10 * ridge;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
  return ldlt.solve(Eigen::MatrixXd(A.transpose() * B));
}

template <typename Graph>
std::map<int, int> FreeIndex(const Graph& g) {
  std::map<int, int> index;
  const bool none_fixed = g.fixed.empty();
  for (const auto& [id, pose] : g.vertices) {
    const bool fixed = none_fixed ? id == g.vertices.begin()->first : g.fixed.count(id) > 0;
    if (!fixed) index[id] = static_cast<int>(index.size());
  }
  return index;
}

Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) S(2, 2) = -1;
  return svd.matrixU() * S * svd.matrixV().transpose();
}

// Translations with the rotations fixed: t_j - t_i = R_i t_ij, weighted by sqrt(tau), for a
// graph whose vertices already carry their final rotations. `rotated(e)` is R_i t_ij and
// `translation(id)` a vertex's current translation, both of dimension D. The D coordinates share
// one matrix (one unknown per free vertex): column r of the result is coordinate r.
template <int D, typename Graph, typename Rotated, typename Translation>
Eigen::MatrixXd SolveTranslations(const Graph& g, const std::map<int, int>& index, Rotated rotated,
                                  Translation translation) {
  Triplets a;
  std::vector<Eigen::Matrix<double, D, 1>> b;
  int row = 0;
  for (const auto& e : g.edges) {
    if (!g.vertices.count(e.from) || !g.vertices.count(e.to)) continue;
    const double w = std::sqrt(internal::IsotropicWeights(e.information).tau);
    Eigen::Matrix<double, D, 1> rhs = w * rotated(e);
    const auto fi = index.find(e.from), fj = index.find(e.to);
    if (fj != index.end()) {
      a.emplace_back(row, fj->second, w);
    } else {
      rhs -= w * translation(e.to);
    }
    if (fi != index.end()) {
      a.emplace_back(row, fi->second, -w);
    } else {
      rhs += w * translation(e.from);
    }
    b.push_back(rhs);
    ++row;
  }
  Eigen::MatrixXd B(row, D);
  for (int r = 0; r < row; ++r) B.row(r) = b[r].transpose();
  return SolveNormal(a, B, static_cast<int>(index.size()));
}

}  // namespace

core::PoseGraph3 ChordalInitialization(const core::PoseGraph3& g) {
  core::PoseGraph3 out = g;
  const auto index = FreeIndex(g);
  const int n = static_cast<int>(index.size());
  if (n == 0) return out;
  // Rotations: R_j - R_i R_ij = 0. Row r of that reads R_j(r,:) = R_i(r,:) R_ij, the same
  // equations for each r: the unknowns are the 3 entries of one row of each free R, and the three
  // rows are three right-hand sides of one system (3 equations per edge, 3n unknowns).
  Triplets a;
  std::vector<Eigen::Matrix3d> b;  // per edge: b[c](r) for the 3 equations c and rows r
  int row = 0;
  for (const auto& e : g.edges) {
    if (!g.vertices.count(e.from) || !g.vertices.count(e.to)) continue;
    const double w = std::sqrt(internal::IsotropicWeights(e.information).kappa);
    const Eigen::Matrix3d Rij = e.T_from_to.RotationMatrix();
    const auto fi = index.find(e.from), fj = index.find(e.to);
    // rhs(c, r) for equation c (column of R_j) and right-hand side r (row of R).
    Eigen::Matrix3d rhs = Eigen::Matrix3d::Zero();
    if (fj == index.end()) rhs -= w * g.vertices.at(e.to).RotationMatrix().transpose();
    if (fi == index.end()) {
      rhs += w * (g.vertices.at(e.from).RotationMatrix() * Rij).transpose();
    }
    for (int c = 0; c < 3; ++c) {
      if (fj != index.end()) a.emplace_back(row + c, 3 * fj->second + c, w);
      if (fi != index.end()) {
        // - R_i(r, k) R_ij(k, c)
        for (int k = 0; k < 3; ++k) a.emplace_back(row + c, 3 * fi->second + k, -w * Rij(k, c));
      }
    }
    b.push_back(rhs);
    row += 3;
  }
  Eigen::MatrixXd B(row, 3);
  for (std::size_t e = 0; e < b.size(); ++e) B.middleRows<3>(3 * static_cast<int>(e)) = b[e];
  const Eigen::MatrixXd x = SolveNormal(a, B, 3 * n);
  for (const auto& [id, k] : index) {
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r) R.row(r) = x.block<3, 1>(3 * k, r).transpose();
    out.vertices[id] = core::Pose3(ProjectToSO3(R), g.vertices.at(id).translation());
  }
  const Eigen::MatrixXd t = SolveTranslations<3>(
      g, index,
      [&](const core::Edge3& e) {
        return Eigen::Vector3d(out.vertices.at(e.from).RotationMatrix() *
                               e.T_from_to.translation());
      },
      [&](int id) { return out.vertices.at(id).translation(); });
  for (const auto& [id, k] : index) {
    out.vertices[id] = core::Pose3(out.vertices[id].rotation(), t.row(k).transpose());
  }
  return out;
}

core::PoseGraph2 ChordalInitialization(const core::PoseGraph2& g) {
  core::PoseGraph2 out = g;
  const auto index = FreeIndex(g);
  const int n = static_cast<int>(index.size());
  if (n == 0) return out;
  // Rotations as (cos, sin): c_j = c_i cos a - s_i sin a, s_j = s_i cos a + c_i sin a.
  Triplets a;
  std::vector<double> b;
  int row = 0;
  for (const auto& e : g.edges) {
    if (!g.vertices.count(e.from) || !g.vertices.count(e.to)) continue;
    const double w = std::sqrt(internal::IsotropicWeights(e.information).kappa);
    const double ca = std::cos(e.T_from_to.theta()), sa = std::sin(e.T_from_to.theta());
    const auto fi = index.find(e.from), fj = index.find(e.to);
    const double ti = g.vertices.at(e.from).theta(), tj = g.vertices.at(e.to).theta();
    // Two equations: [c_j; s_j] - [[ca, -sa], [sa, ca]] [c_i; s_i] = 0.
    for (int r = 0; r < 2; ++r, ++row) {
      double rhs = 0.0;
      if (fj != index.end()) {
        a.emplace_back(row, 2 * fj->second + r, w);
      } else {
        rhs -= w * (r == 0 ? std::cos(tj) : std::sin(tj));
      }
      const double m0 = r == 0 ? ca : sa, m1 = r == 0 ? -sa : ca;
      if (fi != index.end()) {
        a.emplace_back(row, 2 * fi->second, -w * m0);
        a.emplace_back(row, 2 * fi->second + 1, -w * m1);
      } else {
        rhs += w * (m0 * std::cos(ti) + m1 * std::sin(ti));
      }
      b.push_back(rhs);
    }
  }
  const Eigen::VectorXd x = SolveNormal(a, Eigen::Map<const Eigen::VectorXd>(b.data(), row), 2 * n);
  for (const auto& [id, k] : index) {
    const auto& v = g.vertices.at(id);
    out.vertices[id] = core::Pose2(v.x(), v.y(), std::atan2(x(2 * k + 1), x(2 * k)));
  }
  const Eigen::MatrixXd t = SolveTranslations<2>(
      g, index,
      [&](const core::Edge2& e) {
        return Eigen::Vector2d(Eigen::Rotation2Dd(out.vertices.at(e.from).theta()) *
                               e.T_from_to.translation());
      },
      [&](int id) { return out.vertices.at(id).translation(); });
  for (const auto& [id, k] : index) {
    out.vertices[id] = core::Pose2(t(k, 0), t(k, 1), out.vertices[id].theta());
  }
  return out;
}

}  // namespace headway::backend
