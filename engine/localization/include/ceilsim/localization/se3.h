#pragma once
// Rigid-motion helpers for Gauss-Newton on SE(3). A twist xi = (rho, phi) holds translation
// rho (metres) first and rotation phi (radians, axis * angle) second; increments are applied
// on the left, T <- Exp(xi) * T (Barfoot, "State Estimation for Robotics", 2017, Sec. 7.1;
// Sola, Deray & Atchuthan, "A micro Lie theory for state estimation in robotics", 2018).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ceilsim::localization {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Skew-symmetric matrix [v]x with [v]x w = v x w.
Eigen::Matrix3d Hat(const Eigen::Vector3d& v);

// SO(3) exponential (Rodrigues), exact near zero angle by Taylor terms.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi);

// SE(3) exponential: R = ExpSO3(phi), t = V(phi) rho (Barfoot Eq. 7.86).
Eigen::Isometry3d ExpSE3(const Vector6d& xi);

// Angle (radians, in [0, pi]) of the rotation R_a * R_b^T.
double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Scores an estimate against the truth as the shared ICP problem does: |t - t_true| (metres)
// and the angle of R * R_true^T (radians).
struct PoseError {
  double translation = 0.0;
  double rotation = 0.0;
};
PoseError ComparePoses(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth);

// Projects the linear part onto the nearest rotation (SVD), keeping the translation.
Eigen::Isometry3d Orthonormalize(const Eigen::Matrix4d& m);

}  // namespace ceilsim::localization
