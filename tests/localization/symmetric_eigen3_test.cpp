// The closed-form 3 x 3 eigen-decomposition against Eigen's iterative solver, and by hand.
#include "ceilsim/localization/symmetric_eigen3.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace ceilsim::localization {
namespace {

double Norm(const Eigen::Matrix3d& A) { return A.cwiseAbs().maxCoeff(); }

// Residual of the returned eigenpair, relative to |A| (max entry).
double Residual(const Eigen::Matrix3d& A, const SymmetricEigen3& e) {
  const double a = Norm(A);
  return a > 0.0 ? (A * e.smallest_vector - e.values(0) * e.smallest_vector).norm() / a : 0.0;
}

Eigen::Matrix3d Rotated(const Eigen::Vector3d& diagonal, const Eigen::Matrix3d& R) {
  return R * diagonal.asDiagonal() * R.transpose();
}

TEST(SymmetricEigen3Test, ByHand) {
  // [[2, 1, 0], [1, 2, 0], [0, 0, 5]]: eigenvalues 1, 3, 5; the smallest along (1, -1, 0)/sqrt 2.
  Eigen::Matrix3d A;
  A << 2, 1, 0, 1, 2, 0, 0, 0, 5;
  const SymmetricEigen3 e = SmallestEigen(A);
  EXPECT_NEAR(e.values(0), 1.0, 1e-14);
  EXPECT_NEAR(e.values(1), 3.0, 1e-14);
  EXPECT_NEAR(e.values(2), 5.0, 1e-14);
  EXPECT_NEAR(std::abs(e.smallest_vector.x()), std::sqrt(0.5), 1e-14);
  EXPECT_NEAR(e.smallest_vector.x(), -e.smallest_vector.y(), 1e-14);
  EXPECT_NEAR(e.smallest_vector.z(), 0.0, 1e-14);
  // Points of the plane z = 0 (their scatter): the normal is +-z, the smallest eigenvalue 0.
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                   Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(0, -2, 0)})
    S += p * p.transpose();  // mean 0; eigenvalues 0, 2, 8
  const SymmetricEigen3 f = SmallestEigen(S);
  EXPECT_NEAR(f.values(0), 0.0, 1e-15);
  EXPECT_NEAR(f.values(1), 2.0, 1e-14);
  EXPECT_NEAR(f.values(2), 8.0, 1e-14);
  EXPECT_NEAR(std::abs(f.smallest_vector.z()), 1.0, 1e-15);
}

TEST(SymmetricEigen3Test, AgreesWithEigenOnRandomMatrices) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_value = 0.0, worst_residual = 0.0, worst_angle = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix3d A;
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) A(i, j) = A(j, i) = u(rng);
    // Every third one a covariance (positive semi-definite), as the PCA normals give.
    if (trial % 3 == 0) A = A * A.transpose();
    const SymmetricEigen3 e = SmallestEigen(A);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ref(A);
    const double a = Norm(A);
    worst_value = std::max(worst_value, (e.values - ref.eigenvalues()).cwiseAbs().maxCoeff() / a);
    worst_residual = std::max(worst_residual, Residual(A, e));
    EXPECT_NEAR(e.smallest_vector.norm(), 1.0, 1e-15);
    // Where the smallest eigenvalue is well separated, the same direction as Eigen's.
    const Eigen::Vector3d l = ref.eigenvalues();
    if (l(1) - l(0) > 1e-3 * a)
      worst_angle =
          std::max(worst_angle, e.smallest_vector.cross(ref.eigenvectors().col(0)).norm());
  }
  // Measured: 4.0e-15, 1.2e-15 and 1.3e-13.
  EXPECT_LT(worst_value, 1e-14);
  EXPECT_LT(worst_residual, 1e-14);
  EXPECT_LT(worst_angle, 1e-12);
}

TEST(SymmetricEigen3Test, ThinSheetsAsThePcaNormalsSeeThem) {
  // Covariances of noisy patches of a wall: spread 1e-3 m^2 in the plane, 1e-10..1e-5 across,
  // in random orientations: the normal within 1e-14 rad of the truth and of Eigen's, the
  // smallest eigenvalue (the surface variation's numerator) within 1e-17 m^2 of Eigen's
  // (measured: 8e-16 rad, 2.2e-18 m^2).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const double across = std::pow(10.0, -10.0 + 5.0 * (u(rng) + 1.0) / 2.0);
    const Eigen::Matrix3d A =
        Rotated(Eigen::Vector3d(across, 1e-3 * (1.5 + u(rng)), 2e-3 * (1.5 + u(rng))), R);
    const SymmetricEigen3 e = SmallestEigen(A);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ref(A);
    EXPECT_NEAR(e.values(0), ref.eigenvalues()(0), 1e-17);
    EXPECT_LT(e.smallest_vector.cross(R.col(0)).norm(), 1e-14);
    EXPECT_LT(e.smallest_vector.cross(ref.eigenvectors().col(0)).norm(), 1e-14);
  }
}

TEST(SymmetricEigen3Test, RepeatedAndZeroEigenvalues) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    // The smallest double (a line of points: 0, 0, 1), the largest double (a disc), all equal
    // (a ball), and rank 1 scaled far from 1. (The cubic alone is off by up to sqrt(eps) |A| =
    // 1.5e-8 |A| on a repeated pair; measured here: values 3e-15 |A|, residual 7e-16 |A|.)
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 1, 2), Eigen::Vector3d(1, 2, 2),
          Eigen::Vector3d(3, 3, 3), Eigen::Vector3d(0, 0, 1e-140), Eigen::Vector3d(0, 0, 1e140)}) {
      const Eigen::Matrix3d A = Rotated(d, R);
      const SymmetricEigen3 e = SmallestEigen(A);
      const double a = Norm(A);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.values(k) / a, d(k) / a, 1e-14) << d.transpose();
      EXPECT_LT(Residual(A, e), 1e-14) << d.transpose();
      EXPECT_NEAR(e.smallest_vector.norm(), 1.0, 1e-15);
      // In the eigenspace of the smallest: perpendicular to every eigenvector of a larger one.
      for (int k = 0; k < 3; ++k)
        if (d(k) > d(0)) {
          EXPECT_LT(std::abs(e.smallest_vector.dot(R.col(k))), 1e-14);
        }
    }
  }
  // Exactly diagonal, and the zero matrix.
  const SymmetricEigen3 d = SmallestEigen(Eigen::Vector3d(2, 1, 2).asDiagonal());
  EXPECT_EQ(d.values, Eigen::Vector3d(1, 2, 2));
  EXPECT_NEAR(std::abs(d.smallest_vector.y()), 1.0, 1e-15);
  const SymmetricEigen3 z = SmallestEigen(Eigen::Matrix3d::Zero());
  EXPECT_EQ(z.values, Eigen::Vector3d::Zero());
  EXPECT_EQ(z.smallest_vector, Eigen::Vector3d::UnitZ());
  const SymmetricEigen3 i = SmallestEigen(4.0 * Eigen::Matrix3d::Identity());
  EXPECT_EQ(i.values, Eigen::Vector3d::Constant(4.0));
  EXPECT_EQ(i.smallest_vector, Eigen::Vector3d::UnitZ());
}

}  // namespace
}  // namespace ceilsim::localization
