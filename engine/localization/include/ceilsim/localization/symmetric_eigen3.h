#pragma once
// Closed-form eigen-decomposition of a symmetric 3 x 3 matrix for PCA normals (Eberly 2014, "A
// robust eigensolver for 3 x 3 symmetric matrices"): the extreme eigenvalue farther from the
// middle one from the characteristic cubic by the trigonometric method (Smith 1961, "Eigenvalues
// of a symmetric 3 x 3 matrix", Comm. ACM 4(4)), its eigenvector as the largest cross product of
// two rows of A - lambda I, the other two from the 2 x 2 matrix A is in the plane perpendicular
// to it; every eigenvalue the Rayleigh quotient of its vector. No iteration (Eigen's
// SelfAdjointEigenSolver iterates QR steps). Accuracy, including repeated eigenvalues
// (tests/localization/symmetric_eigen3_test.cpp): eigenvalues within 1e-14 |A| (max entry) of
// Eigen's, residual |A v - lambda_min v| within 1e-14 |A|.
#include <Eigen/Core>

namespace ceilsim::localization {

struct SymmetricEigen3 {
  Eigen::Vector3d values = Eigen::Vector3d::Zero();  // ascending
  // Unit eigenvector of values(0); sign arbitrary. When values(0) is a repeated eigenvalue any
  // unit vector of its eigenspace (deterministic); for a multiple of I, (0, 0, 1).
  Eigen::Vector3d smallest_vector = Eigen::Vector3d::UnitZ();
};

// A must be symmetric and finite (only its upper triangle is read).
SymmetricEigen3 SmallestEigen(const Eigen::Matrix3d& A);

}  // namespace ceilsim::localization
