#include "ceilsim/localization/pose_graph.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <stdexcept>

namespace ceilsim::localization {
namespace {

double Wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Eigen::Matrix2d Rot(double yaw) {
  Eigen::Matrix2d R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

}  // namespace

Pose2 Between(const Pose2& a, const Pose2& b) {
  const Eigen::Vector2d t = Rot(a.yaw).transpose() * Eigen::Vector2d(b.x - a.x, b.y - a.y);
  return {t.x(), t.y(), Wrap(b.yaw - a.yaw)};
}

Pose2 Compose(const Pose2& a, const Pose2& r) {
  const Eigen::Vector2d t = Eigen::Vector2d(a.x, a.y) + Rot(a.yaw) * Eigen::Vector2d(r.x, r.y);
  return {t.x(), t.y(), Wrap(a.yaw + r.yaw)};
}

int PoseGraph::AddNode(const Pose2& initial) {
  nodes_.push_back(initial);
  return int(nodes_.size()) - 1;
}

void PoseGraph::AddEdge(const PoseGraphEdge& e) {
  const int n = int(nodes_.size());
  if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n || e.from == e.to)
    throw std::invalid_argument("pose graph edge " + std::to_string(e.from) + " -> " +
                                std::to_string(e.to) + " does not join two of the " +
                                std::to_string(n) + " nodes");
  if (!e.information.allFinite() ||
      (e.information - e.information.transpose()).norm() > 1e-9 * (1.0 + e.information.norm()))
    throw std::invalid_argument("pose graph edge information is not finite and symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(e.information);
  if (es.eigenvalues()(0) < -1e-9 * (1.0 + e.information.norm()))
    throw std::invalid_argument("pose graph edge information is not positive semi-definite");
  edges_.push_back(e);
}

// e = (R_z^T (R_i^T (t_j - t_i) - t_z), yaw_j - yaw_i - yaw_z)   (Grisetti et al., eq. 30)
Eigen::Vector3d PoseGraph::EdgeError(const PoseGraphEdge& e) const {
  const Pose2& a = nodes_[size_t(e.from)];
  const Pose2& b = nodes_[size_t(e.to)];
  const Eigen::Vector2d t = Rot(a.yaw).transpose() * Eigen::Vector2d(b.x - a.x, b.y - a.y);
  const Eigen::Vector2d et =
      Rot(e.measurement.yaw).transpose() * (t - Eigen::Vector2d(e.measurement.x, e.measurement.y));
  return {et.x(), et.y(), Wrap(b.yaw - a.yaw - e.measurement.yaw)};
}

double PoseGraph::Chi2(const PoseGraphOptions& o, bool weighted) const {
  double sum = 0.0;
  for (const PoseGraphEdge& e : edges_) {
    const Eigen::Vector3d r = EdgeError(e);
    const double chi2 = r.dot(e.information * r);
    // The Cauchy cost c^2 log(1 + chi2 / c^2) of a robust edge.
    sum += (weighted && e.robust) ? o.cauchy_scale * o.cauchy_scale *
                                        std::log1p(chi2 / (o.cauchy_scale * o.cauchy_scale))
                                  : chi2;
  }
  return sum;
}

PoseGraphResult PoseGraph::Optimize(const PoseGraphOptions& o) {
  PoseGraphResult res;
  res.initial_chi2 = res.final_chi2 = Chi2(o, false);
  const int n = int(nodes_.size());
  if (n < 2 || edges_.empty()) return res;
  const int dim = 3 * (n - 1);  // node 0 is held
  for (int it = 0; it < o.max_iterations; ++it) {
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(edges_.size() * 36);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);
    for (const PoseGraphEdge& e : edges_) {
      const Pose2& a = nodes_[size_t(e.from)];
      const Pose2& b = nodes_[size_t(e.to)];
      const Eigen::Vector3d r = EdgeError(e);
      const Eigen::Matrix2d Rz = Rot(e.measurement.yaw), Ri = Rot(a.yaw);
      const double c = std::cos(a.yaw), s = std::sin(a.yaw);
      Eigen::Matrix2d dRiT;  // d(R_i^T)/d yaw_i
      dRiT << -s, c, -c, -s;
      const Eigen::Vector2d dt(b.x - a.x, b.y - a.y);
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), B = Eigen::Matrix3d::Zero();
      A.topLeftCorner<2, 2>() = -Rz.transpose() * Ri.transpose();
      A.topRightCorner<2, 1>() = Rz.transpose() * dRiT * dt;
      A(2, 2) = -1.0;
      B.topLeftCorner<2, 2>() = Rz.transpose() * Ri.transpose();
      B(2, 2) = 1.0;
      double w = 1.0;
      if (e.robust) w = 1.0 / (1.0 + r.dot(e.information * r) / (o.cauchy_scale * o.cauchy_scale));
      const Eigen::Matrix3d Om = w * e.information;
      const int blocks[2] = {e.from, e.to};
      const Eigen::Matrix3d* J[2] = {&A, &B};
      for (int p = 0; p < 2; ++p) {
        if (blocks[p] == 0) continue;
        const int vp = 3 * (blocks[p] - 1);
        g.segment<3>(vp) += J[p]->transpose() * Om * r;
        for (int q = 0; q < 2; ++q) {
          if (blocks[q] == 0) continue;
          const int vq = 3 * (blocks[q] - 1);
          const Eigen::Matrix3d Hpq = J[p]->transpose() * Om * *J[q];
          for (int u = 0; u < 3; ++u)
            for (int v = 0; v < 3; ++v) triplets.emplace_back(vp + u, vq + v, Hpq(u, v));
        }
      }
    }
    Eigen::SparseMatrix<double> H(dim, dim);
    H.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
    if (solver.info() != Eigen::Success) {
      res.solved = false;
      break;
    }
    const Eigen::VectorXd dx = solver.solve(-g);
    if (solver.info() != Eigen::Success || !dx.allFinite()) {
      res.solved = false;
      break;
    }
    for (int i = 1; i < n; ++i) {
      Pose2& p = nodes_[size_t(i)];
      p.x += dx(3 * (i - 1));
      p.y += dx(3 * (i - 1) + 1);
      p.yaw = Wrap(p.yaw + dx(3 * (i - 1) + 2));
    }
    res.iterations = it + 1;
    if (dx.cwiseAbs().maxCoeff() < o.epsilon) break;
  }
  res.final_chi2 = Chi2(o, false);
  return res;
}

}  // namespace ceilsim::localization
