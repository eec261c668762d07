#include "ceilsim/localization/motion_prior.h"

#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {

void MotionNoiseBelief::Validate(const std::string& what) const {
  auto check = [&](const char* field, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " must be >= 0");
  };
  check("distance_sigma", distance_sigma);
  check("across_share", across_share);
  check("turn_sigma", turn_sigma);
  check("yaw_per_m", yaw_per_m);
  check("min_translation_sigma", min_translation_sigma);
  check("min_yaw_sigma", min_yaw_sigma);
}

Eigen::Matrix3d PropagateCovariance(const Eigen::Matrix3d& P, const Eigen::Isometry3d& from,
                                    const Eigen::Isometry3d& to, const MotionNoiseBelief& n) {
  const Eigen::Vector3d d = to.translation() - from.translation();
  const double dist = d.head<2>().norm();
  const Eigen::Matrix3d rel = from.linear().transpose() * to.linear();
  const double turn = std::abs(std::atan2(rel(1, 0), rel(0, 0)));
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -d.y();
  F(1, 2) = d.x();
  const Eigen::Vector3d heading = to.linear().col(0);
  const double h = std::atan2(heading.y(), heading.x());
  const double along = n.distance_sigma * dist + n.min_translation_sigma;
  const double across = n.across_share * n.distance_sigma * dist + n.min_translation_sigma;
  const double yaw = n.turn_sigma * turn + n.yaw_per_m * dist + n.min_yaw_sigma;
  Eigen::Matrix2d R;
  R << std::cos(h), -std::sin(h), std::sin(h), std::cos(h);
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q.topLeftCorner<2, 2>() =
      R * Eigen::Vector2d(along * along, across * across).asDiagonal() * R.transpose();
  Q(2, 2) = yaw * yaw;
  const Eigen::Matrix3d out = F * P * F.transpose() + Q;
  return 0.5 * (out + out.transpose()).eval();
}

Eigen::Matrix3d FuseInformation(const Eigen::Matrix3d& P, const Eigen::Matrix3d& information) {
  const Eigen::Matrix3d I = 0.5 * (information + information.transpose()).eval();
  const Eigen::Matrix3d out = (P.inverse() + I).inverse();
  return 0.5 * (out + out.transpose()).eval();
}

}  // namespace ceilsim::localization
