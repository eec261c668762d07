// The motion prior's covariance (engine/localization/motion_prior.h), against hand-computed
// values: one straight metre, the lever of a yaw error, a turn in place, fusion, bad input.
#include "ceilsim/localization/motion_prior.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d Planar(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.6);
  return T;
}

MotionNoiseBelief NoFloors() {
  MotionNoiseBelief n;
  n.min_translation_sigma = 0.0;
  n.min_yaw_sigma = 0.0;
  return n;
}

TEST(MotionPriorTest, OneStraightMetreAddsTheOdometryModelsVariances) {
  // 5 % along, a tenth of it across, 0.5 deg/m of yaw; from a known pose.
  const Eigen::Matrix3d P =
      PropagateCovariance(Eigen::Matrix3d::Zero(), Planar(0, 0, 0), Planar(1, 0, 0), NoFloors());
  EXPECT_NEAR(P(0, 0), 0.05 * 0.05, 1e-15);
  EXPECT_NEAR(P(1, 1), 0.005 * 0.005, 1e-15);
  EXPECT_NEAR(P(2, 2), std::pow(0.5 * kPi / 180.0, 2), 1e-15);
  EXPECT_NEAR(P(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(P(0, 2), 0.0, 1e-15);
  // Heading +y: the along variance moves to y.
  const Eigen::Matrix3d Q = PropagateCovariance(Eigen::Matrix3d::Zero(), Planar(0, 0, kPi / 2),
                                                Planar(0, 1, kPi / 2), NoFloors());
  EXPECT_NEAR(Q(1, 1), 0.05 * 0.05, 1e-15);
  EXPECT_NEAR(Q(0, 0), 0.005 * 0.005, 1e-15);
}

TEST(MotionPriorTest, AYawErrorBecomesAPositionErrorAlongTheLever) {
  MotionNoiseBelief quiet = NoFloors();
  quiet.distance_sigma = quiet.turn_sigma = quiet.yaw_per_m = 0.0;
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  P(2, 2) = 0.01 * 0.01;  // 0.01 rad of yaw
  // 2 m along +x: a yaw error e moves the end by 2 e across, in +y.
  const Eigen::Matrix3d A = PropagateCovariance(P, Planar(0, 0, 0), Planar(2, 0, 0), quiet);
  EXPECT_NEAR(A(1, 1), 4e-4, 1e-15);
  EXPECT_NEAR(A(1, 2), 2e-4, 1e-15);
  EXPECT_NEAR(A(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(A(2, 2), 1e-4, 1e-15);
  // 2 m along +y: the end moves by -2 e in x.
  const Eigen::Matrix3d B =
      PropagateCovariance(P, Planar(0, 0, kPi / 2), Planar(0, 2, kPi / 2), quiet);
  EXPECT_NEAR(B(0, 0), 4e-4, 1e-15);
  EXPECT_NEAR(B(0, 2), -2e-4, 1e-15);
  EXPECT_NEAR(B(1, 1), 0.0, 1e-15);
}

TEST(MotionPriorTest, ATurnInPlaceAddsTurnSigmaTimesTheAngle) {
  // 90 deg at 2 deg per radian: sigma = pi deg; with the floors (0.5 mm, 1e-4 rad) added.
  const MotionNoiseBelief n;
  const Eigen::Matrix3d P =
      PropagateCovariance(Eigen::Matrix3d::Zero(), Planar(1, 1, 0), Planar(1, 1, kPi / 2), n);
  EXPECT_NEAR(P(2, 2), std::pow(kPi * kPi / 180.0 + 1e-4, 2), 1e-15);
  EXPECT_NEAR(P(0, 0), 5e-4 * 5e-4, 1e-15);
  EXPECT_NEAR(P(1, 1), 5e-4 * 5e-4, 1e-15);
}

TEST(MotionPriorTest, FusionNarrowsOnlyTheInformedDirections) {
  const Eigen::Matrix3d P = 1e-4 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d I = Eigen::Vector3d(1e4, 0.0, 3e4).asDiagonal();
  const Eigen::Matrix3d F = FuseInformation(P, I);
  EXPECT_NEAR(F(0, 0), 5e-5, 1e-15);    // 1 / (1e4 + 1e4)
  EXPECT_NEAR(F(1, 1), 1e-4, 1e-15);    // nothing told: unchanged
  EXPECT_NEAR(F(2, 2), 2.5e-5, 1e-15);  // 1 / (1e4 + 3e4)
  EXPECT_NEAR(F(0, 1), 0.0, 1e-15);
}

TEST(MotionPriorTest, BadBeliefsNameTheirField) {
  MotionNoiseBelief n;
  n.turn_sigma = -0.1;
  try {
    n.Validate("localization");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("localization.turn_sigma = -0.1"), std::string::npos)
        << e.what();
  }
  n = {};
  n.distance_sigma = std::nan("");
  EXPECT_THROW(n.Validate("x"), InputError);
}

}  // namespace
}  // namespace ceilsim::localization
