#include "ceilsim/localization/se3.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/pose.h"

namespace ceilsim::localization {
namespace {

TEST(Se3Test, HatIsCrossProduct) {
  const Eigen::Vector3d a(1, 2, 3), b(-4, 0.5, 2);
  EXPECT_NEAR((Hat(a) * b - a.cross(b)).norm(), 0.0, 1e-15);
}

TEST(Se3Test, ExpSO3QuarterTurnAboutZTakesXToY) {
  const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(0, 0, kPi / 2));
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((ExpSO3(Eigen::Vector3d::Zero()) - Eigen::Matrix3d::Identity()).norm(), 0.0, 0.0);
}

TEST(Se3Test, ExpSE3PureTranslationAndScrew) {
  Vector6d xi;
  xi << 0.3, -0.2, 0.1, 0, 0, 0;
  const Eigen::Isometry3d T = ExpSE3(xi);
  EXPECT_NEAR((T.translation() - Eigen::Vector3d(0.3, -0.2, 0.1)).norm(), 0.0, 1e-15);
  // Screw motion: rotation pi about z with rho = (0, 0, 1) moves along z by 1 and, as
  // V = I + (2/pi^2) K + ..., leaves x, y at 0 (axis through the origin).
  xi << 0, 0, 1, 0, 0, kPi;
  const Eigen::Isometry3d S = ExpSE3(xi);
  EXPECT_NEAR((S.translation() - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-12);
  // rho = (1, 0, 0), quarter turn about z: t = V rho = (sin t / t, (1 - cos t) / t, 0) * 1.
  xi << 1, 0, 0, 0, 0, kPi / 2;
  const Eigen::Isometry3d Q = ExpSE3(xi);
  EXPECT_NEAR(Q.translation().x(), 2.0 / kPi, 1e-12);
  EXPECT_NEAR(Q.translation().y(), 2.0 / kPi, 1e-12);
}

TEST(Se3Test, ExpSE3SmallAngleBranchMatchesLargeAngleBranch) {
  Vector6d a, b;
  a << 0.1, 0.2, 0.3, 0, 0, 1.1e-5;  // above the Taylor switch (theta^2 = 1.21e-10)
  b << 0.1, 0.2, 0.3, 0, 0, 0.9e-5;  // below it
  const Eigen::Isometry3d Ta = ExpSE3(a), Tb = ExpSE3(b);
  // The two differ by 2e-6 rad of rotation, i.e. ~1e-6 m in t; no jump at the switch.
  EXPECT_NEAR((Ta.translation() - Tb.translation()).norm(), 0.0, 2e-6);
  EXPECT_NEAR(RotationAngle(Ta.linear(), Tb.linear()), 2e-6, 1e-12);
}

TEST(Se3Test, ComparePosesScoresTranslationAndAngle) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  a.translation() = Eigen::Vector3d(3, 4, 0);
  a.linear() = Eigen::AngleAxisd(Deg2Rad(0.01), Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const PoseError e = ComparePoses(a, b);
  EXPECT_NEAR(e.translation, 5.0, 1e-15);
  EXPECT_NEAR(e.rotation, Deg2Rad(0.01), 1e-15);
}

TEST(Se3Test, OrthonormalizeRestoresARotation) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 1) = 1e-4;  // skewed
  m(1, 3) = 2.0;
  const Eigen::Isometry3d T = Orthonormalize(m);
  EXPECT_NEAR((T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-14);
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-14);
  EXPECT_EQ(T.translation().y(), 2.0);
}

}  // namespace
}  // namespace ceilsim::localization
