#include "ceilsim/core/pose.h"

#include <gtest/gtest.h>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

Eigen::Vector3d Forward(const Pose& p) { return p.Rotation() * Eigen::Vector3d::UnitX(); }
Eigen::Vector3d Left(const Pose& p) { return p.Rotation() * Eigen::Vector3d::UnitY(); }

TEST(PoseTest, YawZeroLooksAlongPlusX) {
  Pose p;
  EXPECT_NEAR((Forward(p) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-12);
}

TEST(PoseTest, PositiveYawTurnsCounterClockwise) {
  Pose p;
  p.yaw = Deg2Rad(90);
  EXPECT_NEAR((Forward(p) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
}

TEST(PoseTest, PositivePitchLooksUp) {
  Pose p;
  p.pitch = Deg2Rad(30);
  EXPECT_NEAR(Forward(p).z(), 0.5, 1e-12);
  EXPECT_NEAR(Forward(p).x(), std::sqrt(3.0) / 2, 1e-12);
}

TEST(PoseTest, PositiveRollLiftsTheLeftSide) {
  Pose p;
  p.roll = Deg2Rad(30);
  EXPECT_NEAR(Left(p).z(), 0.5, 1e-12);
}

TEST(PoseTest, IsometryRoundTrip) {
  Pose p;
  p.position = {1, 2, 3};
  p.yaw = 0.7;
  p.pitch = -0.4;
  p.roll = 0.2;
  const Pose q = Pose::FromIsometry(p.ToIsometry());
  EXPECT_NEAR(q.yaw, p.yaw, 1e-12);
  EXPECT_NEAR(q.pitch, p.pitch, 1e-12);
  EXPECT_NEAR(q.roll, p.roll, 1e-12);
  EXPECT_NEAR((q.position - p.position).norm(), 0.0, 1e-12);
}

TEST(PoseTest, OpticalFrameZIsForwardYIsDown) {
  Pose p;
  p.yaw = Deg2Rad(90);
  const Eigen::Isometry3d opt = BodyToOpticalPose(p.ToIsometry());
  EXPECT_NEAR((opt.linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);  // forward
  EXPECT_NEAR((opt.linear().col(1) + Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);  // down
  EXPECT_NEAR((opt.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 0.0,
              1e-12);  // right = east when facing north
  EXPECT_NEAR((OpticalToBodyPose(opt).matrix() - p.ToIsometry().matrix()).norm(), 0.0, 1e-12);
}

TEST(PoseTest, ParsePoseDegreesAndErrors) {
  const Pose p = ParsePose("1,2,0.5,90,-10,5", "--pose");
  EXPECT_DOUBLE_EQ(p.position.x(), 1.0);
  EXPECT_NEAR(p.yaw, kPi / 2, 1e-15);
  EXPECT_NEAR(p.pitch, Deg2Rad(-10), 1e-15);
  try {
    ParsePose("1,2,x,0,0,0", "--pose");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--pose"), std::string::npos);
  }
  EXPECT_THROW(ParsePose("1,2,3", "--pose"), InputError);
  EXPECT_THROW(ParsePose("1,2,3,4,5,nan", "--pose"), InputError);
}

TEST(PoseTest, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(kPi), kPi, 1e-12);
}

}  // namespace
}  // namespace ceilsim
