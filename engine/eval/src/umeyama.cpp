#include "ceilsim/eval/umeyama.h"

#include <Eigen/Dense>
#include <cassert>

namespace ceilsim::eval {

Eigen::Matrix4d Umeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                        bool with_scale) {
  assert(src.size() == dst.size() && !src.empty());
  const double n = double(src.size());
  Eigen::Vector3d mu_x = Eigen::Vector3d::Zero(), mu_y = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < src.size(); ++i) {
    mu_x += src[i];
    mu_y += dst[i];
  }
  mu_x /= n;
  mu_y /= n;
  // Eq. (36)-(38): covariance Sigma_xy = 1/n sum (y - mu_y)(x - mu_x)^T, variance of x.
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  double var_x = 0.0;
  for (size_t i = 0; i < src.size(); ++i) {
    const Eigen::Vector3d x = src[i] - mu_x, y = dst[i] - mu_y;
    sigma += y * x.transpose();
    var_x += x.squaredNorm();
  }
  sigma /= n;
  var_x /= n;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Eq. (39)/(43): S = diag(1, 1, -1) when det(U) det(V) < 0 (a reflection would fit better).
  Eigen::Vector3d s_diag = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s_diag(2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * s_diag.asDiagonal() * svd.matrixV().transpose();
  // Eq. (42): c = tr(D S) / sigma_x^2.
  const double c = (with_scale && var_x > 0) ? svd.singularValues().dot(s_diag) / var_x : 1.0;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = c * R;
  T.topRightCorner<3, 1>() = mu_y - c * R * mu_x;  // Eq. (41)
  return T;
}

}  // namespace ceilsim::eval
