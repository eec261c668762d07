#include "ceilsim/localization/symmetric_eigen3.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ceilsim::localization {
namespace {

// A unit vector perpendicular to r (r != 0): r crossed with the axis it is least aligned with.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& r) {
  const Eigen::Vector3d a = r.cwiseAbs();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  if (a.x() <= a.y() && a.x() <= a.z())
    axis.x() = 1.0;
  else if (a.y() <= a.z())
    axis.y() = 1.0;
  else
    axis.z() = 1.0;
  return r.cross(axis).normalized();
}

// The unit kernel of the symmetric M (rank 2, or numerically less): the largest cross
// product of two of its rows, which are all perpendicular to the kernel. Rank <= 1: a unit
// vector perpendicular to the largest row (any vector for M = 0).
Eigen::Vector3d Kernel(const Eigen::Matrix3d& M) {
  const Eigen::Vector3d r0 = M.row(0).transpose(), r1 = M.row(1).transpose(),
                        r2 = M.row(2).transpose();
  const Eigen::Vector3d c01 = r0.cross(r1), c02 = r0.cross(r2), c12 = r1.cross(r2);
  const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
  const double best = std::max({n01, n02, n12});
  const double s0 = r0.squaredNorm(), s1 = r1.squaredNorm(), s2 = r2.squaredNorm();
  const double rows = std::max({s0, s1, s2});
  // A cross product this small against the rows' norms: the rows are parallel (rank <= 1).
  if (best > 1e-28 * rows * rows) {
    const Eigen::Vector3d& v = n01 >= n02 && n01 >= n12 ? c01 : (n02 >= n12 ? c02 : c12);
    return v / std::sqrt(best);
  }
  if (!(rows > 0.0)) return Eigen::Vector3d::UnitZ();
  return Perpendicular(s0 >= s1 && s0 >= s2 ? r0 : (s1 >= s2 ? r1 : r2));
}

}  // namespace

SymmetricEigen3 SmallestEigen(const Eigen::Matrix3d& A) {
  // Eberly (2014, "A robust eigensolver for 3 x 3 symmetric matrices", Geometric Tools): the
  // eigenvalues from the cubic (Smith 1961) are accurate to |A| eps only where they are
  // distinct; a pair that (nearly) coincides comes out with an error up to sqrt(eps) |A|. So
  // only the extreme eigenvalue farther from the middle one is taken from the cubic, with its
  // eigenvector (the kernel of A - lambda I, well conditioned there); the other two are those
  // of the 2 x 2 matrix A is in the plane perpendicular to it, solved in closed form, and
  // every eigenvalue is the Rayleigh quotient of its vector.
  SymmetricEigen3 out;
  const Eigen::Matrix3d S = A.selfadjointView<Eigen::Upper>();
  const double s = S.cwiseAbs().maxCoeff();
  if (!(s > 0.0)) return out;  // the zero matrix: every vector, eigenvalues 0
  // Scaled to entries of at most 1 (no overflow or underflow in the cubic's coefficients) and
  // shifted by the mean eigenvalue m: B = (S - m I) / s is traceless.
  const Eigen::Matrix3d As = S / s;
  const double m = As.trace() / 3.0;
  const Eigen::Matrix3d B = As - m * Eigen::Matrix3d::Identity();
  // p = |B|_F^2 / 6 and q = det(B) / 2: B's eigenvalues are 2 sqrt(p) cos(phi + 2 pi k / 3)
  // with cos(3 phi) = q / p^(3/2).
  const double p = B.squaredNorm() / 6.0;
  if (!(p > 0.0)) {  // A = m I
    out.values.setConstant(A(0, 0));
    return out;
  }
  const double sp = std::sqrt(p);
  const double c = std::clamp(0.5 * B.determinant() / (p * sp), -1.0, 1.0);
  const double phi = std::acos(c) / 3.0;  // in [0, pi/3]
  constexpr double kTwoThirdsPi = 2.0943951023931954923;
  const double hi = 2.0 * sp * std::cos(phi);                 // largest of B
  const double lo = 2.0 * sp * std::cos(phi + kTwoThirdsPi);  // smallest of B
  const double mid = -hi - lo;
  // The extreme farther from the middle one; its vector e, then the plane perpendicular to it.
  const bool low_alone = mid - lo >= hi - mid;
  const Eigen::Vector3d e = Kernel(B - (low_alone ? lo : hi) * Eigen::Matrix3d::Identity());
  const Eigen::Vector3d u = Perpendicular(e), w = e.cross(u).normalized();
  // As in the basis (u, w): [[a, b], [b, d]], eigenvalues (a + d) / 2 -+ rad.
  const Eigen::Vector3d Au = As * u, Aw = As * w;
  const double a = u.dot(Au), b = u.dot(Aw), d = w.dot(Aw);
  const double half = 0.5 * (a - d), rad = std::hypot(half, b);
  // The smaller one's vector, from the better conditioned row of [[a, b], [b, d]] - (t - rad) I.
  Eigen::Vector2d x(1.0, 0.0);
  if (rad > 0.0) x = half >= 0.0 ? Eigen::Vector2d(-b, half + rad) : Eigen::Vector2d(half - rad, b);
  const Eigen::Vector3d small = (x.x() * u + x.y() * w).normalized();
  const Eigen::Vector3d big = e.cross(small);  // the third eigenvector (unit: e, small orthonormal)
  const double le = e.dot(As * e), ls = small.dot(As * small), lb = big.dot(As * big);
  // Ascending (the Rayleigh quotients keep the order but for rounding when two coincide).
  Eigen::Vector3d v(le, ls, lb);
  std::sort(v.data(), v.data() + 3);
  out.values = v * s;
  out.smallest_vector = low_alone ? e : small;
  return out;
}

}  // namespace ceilsim::localization
