#include "ceilsim/localization/registration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/se3.h"

namespace ceilsim::localization {
namespace {

// Fixed chunk size: part of the arithmetic's definition (sums are formed per chunk), so it
// must not depend on the thread count.
constexpr size_t kChunk = 256;
// Planar point-to-plane skips pairs whose target normal is within 45 deg of vertical.
constexpr double kPlanarMaxNormalZ = 0.7071067811865476;

inline double Square(double x) { return x * x; }

struct ChunkSum {
  Matrix6d JTJ = Matrix6d::Zero();
  Vector6d JTr = Vector6d::Zero();
  double squared_distance = 0.0;  // of inlier pairs
  size_t inliers = 0;

  void operator+=(const ChunkSum& o) {
    JTJ += o.JTJ;
    JTr += o.JTr;
    squared_distance += o.squared_distance;
    inliers += o.inliers;
  }
};

// One pass over the source at pose T: correspondences and, when `linearize`, the weighted
// normal equations J^T W J, J^T W r with left-perturbation Jacobians (docs Eq. 5-6).
ChunkSum Linearize(const std::vector<Eigen::Vector3d>& source, const RegistrationTarget& target,
                   const Eigen::Isometry3d& T, double max_distance, double kernel_scale,
                   IcpMethod method, bool linearize, int threads, std::vector<int64_t>* hint,
                   const std::vector<double>* weights, bool planar,
                   const std::vector<Eigen::Vector3d>* normals = nullptr,
                   double min_normal_dot = 0.0) {
  const double mu = kernel_scale * kernel_scale;
  // Rotations act about the sensor's position c (not the target's origin): the perturbation
  // Exp_c(xi) = Trans(c) Exp(xi) Trans(-c). Yaw then means turning in place, so the
  // information's eigen-directions separate turning from sliding (the degeneracy test needs it).
  const Eigen::Vector3d centre = T.translation();
  std::vector<ChunkSum> sums(parallel::ChunkCount(source.size(), kChunk));
  const auto& tp = target.points();
  const auto& tn = target.normals();
  parallel::ForEachChunk(source.size(), kChunk, threads, [&](size_t c, size_t begin, size_t end) {
    ChunkSum s;
    for (size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d p = T * source[i];
      // The previous iteration's partner bounds the nearest distance from above, so the search
      // starts with that radius (exact: the bound is only widened by a rounding margin).
      double radius = max_distance;
      if ((*hint)[i] >= 0)
        radius = std::min(radius, (p - tp[size_t((*hint)[i])]).norm() * (1.0 + 1e-9) + 1e-12);
      double d2 = 0.0;
      const int64_t j = target.Nearest(p, radius, &d2);
      (*hint)[i] = j;
      if (j < 0) continue;
      ++s.inliers;
      s.squared_distance += d2;
      if (!linearize) continue;
      if (method == IcpMethod::kPointToPlane) {
        const Eigen::Vector3d& n = tn[size_t(j)];
        // Planar: a floor or ceiling pair informs only z, roll and pitch, which are held; its
        // normal's small horizontal part would only add noise to x, y and yaw.
        if (planar && std::abs(n.z()) > kPlanarMaxNormalZ) continue;
        // Normal compatibility: a pair whose surfaces face different ways (a floor point
        // nearest a wall's foot) says nothing true about the pose.
        if (normals && min_normal_dot > 0.0) {
          const Eigen::Vector3d& ns = (*normals)[i];
          if (ns.squaredNorm() > 0.0 && std::abs((T.linear() * ns).dot(n)) < min_normal_dot)
            continue;
        }
        const double r = n.dot(p - tp[size_t(j)]);
        Vector6d J;
        J.head<3>() = n;
        J.tail<3>() = (p - centre).cross(n);
        const double w = Square(mu / (mu + r * r)) * (weights ? (*weights)[i] : 1.0);
        s.JTJ.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
        s.JTr += J * (w * r);
      } else {
        const Eigen::Vector3d r = p - tp[size_t(j)];
        Eigen::Matrix<double, 3, 6> J;
        J.leftCols<3>().setIdentity();
        J.rightCols<3>() = -Hat(p - centre);
        const double w = Square(mu / (mu + d2)) * (weights ? (*weights)[i] : 1.0);
        s.JTJ.selfadjointView<Eigen::Upper>().rankUpdate(J.transpose(), w);
        s.JTr += J.transpose() * (w * r);
      }
    }
    sums[c] = s;
  });
  ChunkSum total;
  for (const ChunkSum& s : sums) total += s;  // chunk order: deterministic
  total.JTJ = total.JTJ.selfadjointView<Eigen::Upper>();
  return total;
}

void Summarize(const ChunkSum& s, size_t n, RegistrationResult* out) {
  out->inliers = s.inliers;
  out->fitness = n ? double(s.inliers) / double(n) : 0.0;
  out->inlier_rmse = s.inliers ? std::sqrt(s.squared_distance / double(s.inliers)) : 0.0;
}

}  // namespace

void RegistrationOptions::Validate() const {
  const auto& c = convergence;
  if (!(max_normal_angle >= 0.0 && max_normal_angle <= kPi / 2))
    throw InputError("max_normal_angle: " + std::to_string(max_normal_angle) +
                     " rad is not in [0, pi/2]");
  if (c.max_iterations < 1 || c.max_iterations > 10000)
    throw InputError("max_iterations: " + std::to_string(c.max_iterations) + " not in 1..10000");
  if (!(c.translation_epsilon >= 0.0) || !std::isfinite(c.translation_epsilon))
    throw InputError("translation_epsilon: " + std::to_string(c.translation_epsilon) +
                     " is not a length >= 0");
  if (!(c.rotation_epsilon >= 0.0) || !std::isfinite(c.rotation_epsilon))
    throw InputError("rotation_epsilon: " + std::to_string(c.rotation_epsilon) +
                     " is not an angle >= 0");
  if (!(c.max_correspondence_distance > 0.0) || !std::isfinite(c.max_correspondence_distance))
    throw InputError("max_correspondence_distance: " +
                     std::to_string(c.max_correspondence_distance) + " is not a length > 0");
  if (!(kernel_scale >= 0.0) || !std::isfinite(kernel_scale))
    throw InputError("kernel_scale: " + std::to_string(kernel_scale) + " is not a length >= 0");
  if (!prior_weight.allFinite() || (prior_weight.array() < 0.0).any())
    throw InputError("prior_weight: every weight must be finite and >= 0");
  if (!prior_information.allFinite() ||
      (prior_information - prior_information.transpose()).cwiseAbs().maxCoeff() >
          1e-9 * std::max(1.0, prior_information.cwiseAbs().maxCoeff()) ||
      (prior_information.diagonal().array() < 0.0).any())
    throw InputError("prior_information: must be finite, symmetric, with a diagonal >= 0");
  if (!(degeneracy_threshold >= 0.0) || !std::isfinite(degeneracy_threshold))
    throw InputError("degeneracy_threshold: " + std::to_string(degeneracy_threshold) +
                     " is not >= 0");
  if (threads < 1 || threads > 256)
    throw InputError("threads: " + std::to_string(threads) + " not in 1..256");
}

RegistrationResult Register(const std::vector<Eigen::Vector3d>& source,
                            const RegistrationTarget& target, const Eigen::Isometry3d& T_init,
                            const RegistrationOptions& options) {
  return Register(source, {}, target, T_init, options);
}

RegistrationResult Register(const std::vector<Eigen::Vector3d>& source,
                            const std::vector<double>& weights, const RegistrationTarget& target,
                            const Eigen::Isometry3d& T_init, const RegistrationOptions& options) {
  return Register(source, weights, {}, target, T_init, options);
}

RegistrationResult Register(const std::vector<Eigen::Vector3d>& source,
                            const std::vector<double>& weights,
                            const std::vector<Eigen::Vector3d>& source_normals,
                            const RegistrationTarget& target, const Eigen::Isometry3d& T_init,
                            const RegistrationOptions& options) {
  options.Validate();
  if (!source_normals.empty() && source_normals.size() != source.size())
    throw std::invalid_argument("Register: " + std::to_string(source_normals.size()) +
                                " normals for " + std::to_string(source.size()) + " source points");
  const std::vector<Eigen::Vector3d>* N = source_normals.empty() ? nullptr : &source_normals;
  const double min_dot = options.max_normal_angle > 0.0 ? std::cos(options.max_normal_angle) : 0.0;
  if (!weights.empty() && weights.size() != source.size())
    throw std::invalid_argument("Register: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(source.size()) + " source points");
  for (double w : weights)
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("Register: a source weight is negative or not finite");
  const std::vector<double>* W = weights.empty() ? nullptr : &weights;
  if (options.method == IcpMethod::kPointToPlane && !target.has_normals())
    throw std::logic_error("Register: point-to-plane needs target normals");
  const auto& c = options.convergence;
  const double tau = c.max_correspondence_distance;
  const double k = options.kernel_scale > 0.0 ? options.kernel_scale : tau / 3.0;
  RegistrationResult out;
  out.pose = T_init;
  std::vector<int64_t> hint(source.size(), -1);
  ChunkSum last;  // the last iteration's pairs
  for (int it = 0; it < c.max_iterations; ++it) {
    const ChunkSum s = Linearize(source, target, out.pose, tau, k, options.method, true,
                                 options.threads, &hint, W, options.planar, N, min_dot);
    last = s;
    if (s.inliers < 6) break;  // too few pairs to fix 6 degrees of freedom
    // Gauss-Newton step (docs Eq. 7): (J^T W J) xi = -J^T W r, then T <- Exp(xi) T.
    Matrix6d H = s.JTJ;
    Vector6d g = s.JTr;
    // Prior residual e(xi) ~= e0 + xi for the left perturbation Exp(xi) T.
    const Eigen::Matrix3d dR = out.pose.linear() * T_init.linear().transpose();
    Vector6d e0;
    // (in the frame centred on the current position c = out.pose.translation())
    e0.head<3>() = dR * (out.pose.translation() - T_init.translation());
    const Eigen::AngleAxisd aa(dR);
    e0.tail<3>() = aa.angle() * aa.axis();
    out.information = s.JTJ;
    if (!options.prior_information.isZero()) {
      H += options.prior_information;
      g += options.prior_information * e0;
    } else if (!options.prior_weight.isZero()) {
      H.diagonal() += options.prior_weight;
      g += options.prior_weight.cwiseProduct(e0);
    }
    // The free degrees of freedom: all six, or x, y, yaw for planar registration.
    const std::vector<int> free =
        options.planar ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
    const int nf = int(free.size());
    Eigen::MatrixXd Hd(nf, nf);
    for (int a = 0; a < nf; ++a)
      for (int b = 0; b < nf; ++b) Hd(a, b) = s.JTJ(free[size_t(a)], free[size_t(b)]);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hd);
    out.information_eigenvalues = eig.eigenvalues();
    out.degenerate_directions = 0;
    if (options.degeneracy_threshold > 0.0) {
      // Zhang, Kaess & Singh (2016): along eigen-directions of the data's information below
      // the threshold the scan says nothing reliable; hold them at T_init (a stiff prior there).
      const double stiff = 1e6 * std::max(1.0, eig.eigenvalues().maxCoeff());
      for (int e = 0; e < nf; ++e) {
        if (eig.eigenvalues()(e) >= options.degeneracy_threshold) continue;
        ++out.degenerate_directions;
        Vector6d v = Vector6d::Zero();
        for (int a = 0; a < nf; ++a) v(free[size_t(a)]) = eig.eigenvectors()(a, e);
        H += stiff * v * v.transpose();
        g += stiff * v * v.dot(e0);
      }
    }
    Vector6d xi = Vector6d::Zero();
    {
      Eigen::MatrixXd Hf(nf, nf);
      Eigen::VectorXd gf(nf);
      for (int a = 0; a < nf; ++a) {
        gf(a) = g(free[size_t(a)]);
        for (int b = 0; b < nf; ++b) Hf(a, b) = H(free[size_t(a)], free[size_t(b)]);
      }
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(Hf);
      if (ldlt.info() != Eigen::Success) break;
      const Eigen::VectorXd xf = ldlt.solve(-gf);
      for (int a = 0; a < nf; ++a) xi(free[size_t(a)]) = xf(a);
    }
    if (!xi.allFinite()) break;
    {
      Eigen::Isometry3d shift = Eigen::Isometry3d::Identity(), back = Eigen::Isometry3d::Identity();
      shift.translation() = out.pose.translation();
      back.translation() = -out.pose.translation();
      out.pose = shift * ExpSE3(xi) * back * out.pose;
    }
    out.iterations = it + 1;
    if (xi.head<3>().norm() < c.translation_epsilon && xi.tail<3>().norm() < c.rotation_epsilon) {
      out.converged = true;
      break;
    }
  }
  if (options.converged_pairs_as_final && out.converged) {
    Summarize(last, source.size(), &out);
    return out;
  }
  const ChunkSum final_pass = Linearize(source, target, out.pose, tau, k, options.method, false,
                                        options.threads, &hint, W, options.planar);
  Summarize(final_pass, source.size(), &out);
  return out;
}

RegistrationResult EvaluateRegistration(const std::vector<Eigen::Vector3d>& source,
                                        const RegistrationTarget& target,
                                        const Eigen::Isometry3d& pose,
                                        double max_correspondence_distance, int threads) {
  RegistrationOptions check;
  check.convergence.max_correspondence_distance = max_correspondence_distance;
  check.threads = threads;
  check.Validate();
  RegistrationResult out;
  out.pose = pose;
  std::vector<int64_t> hint(source.size(), -1);
  Summarize(Linearize(source, target, pose, max_correspondence_distance, 1.0,
                      IcpMethod::kPointToPoint, false, threads, &hint, nullptr, false),
            source.size(), &out);
  return out;
}

IcpMethod ParseIcpMethod(const std::string& text, const std::string& what) {
  if (text == "point2plane") return IcpMethod::kPointToPlane;
  if (text == "point2point") return IcpMethod::kPointToPoint;
  throw InputError(what + ": '" + text + "' is not a method (point2plane or point2point)");
}

const char* IcpMethodName(IcpMethod method) {
  return method == IcpMethod::kPointToPlane ? "point2plane" : "point2point";
}

}  // namespace ceilsim::localization
