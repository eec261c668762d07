#include "ceilsim/robot/odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/robot/robot.h"

namespace ceilsim {
namespace {

TEST(OdometryTest, NoiseStatisticsMatchTheConfiguredSigmas) {
  OdometryNoise n;
  n.distance_sigma = 0.05;
  n.turn_sigma = 0.04;
  n.yaw_bias_per_m = 0.0;
  Rng rng(7);
  const int N = 100000;
  double sd = 0, sd2 = 0, st = 0, st2 = 0;
  for (int i = 0; i < N; ++i) {
    const OdometryReading d = CorruptOdometry({0.5, 0.0, false}, n, rng);
    sd += d.distance - 0.5;
    sd2 += (d.distance - 0.5) * (d.distance - 0.5);
    const OdometryReading t = CorruptOdometry({0.0, 2.0, false}, n, rng);
    st += t.turn - 2.0;
    st2 += (t.turn - 2.0) * (t.turn - 2.0);
    ASSERT_EQ(t.distance, 0.0);  // a turn in place reports no distance
  }
  // sigma = 5 % of 0.5 m = 0.025 m; 0.04 rad/rad of 2 rad = 0.08 rad. 1 % tolerance on sigma
  // is ~4.5 standard errors at N = 1e5.
  EXPECT_NEAR(sd / N, 0.0, 0.0005);
  EXPECT_NEAR(std::sqrt(sd2 / N), 0.025, 0.00025);
  EXPECT_NEAR(st / N, 0.0, 0.0015);
  EXPECT_NEAR(std::sqrt(st2 / N), 0.08, 0.0008);
}

TEST(OdometryTest, YawBiasPerMetreIsConstant) {
  OdometryNoise n;
  n.yaw_bias_per_m = 0.01;
  Rng rng(1);
  const OdometryReading r = CorruptOdometry({-2.0, 0.0, false}, n, rng);
  EXPECT_DOUBLE_EQ(r.turn, 0.02);
  EXPECT_DOUBLE_EQ(r.distance, -2.0);
}

TEST(OdometryTest, SameSeedSameReadings) {
  const OdometryNoise n = OdometryNoise::Default(3);
  Rng a(3), b(3);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(CorruptOdometry({0.1, 0.2, false}, n, a).distance,
              CorruptOdometry({0.1, 0.2, false}, n, b).distance);
  }
}

TEST(OdometryTest, DefaultMatchesTheDocumentedScenario) {
  const OdometryNoise n = OdometryNoise::Default(0);
  EXPECT_DOUBLE_EQ(n.distance_sigma, 0.05);
  EXPECT_NEAR(n.turn_sigma, 2.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_NEAR(n.yaw_bias_per_m, 0.5 * 3.14159265358979323846 / 180.0, 1e-15);
}

TEST(OdometryTest, ValidateRejectsNegativeSigma) {
  OdometryNoise n;
  n.distance_sigma = -0.1;
  try {
    n.Validate("scenario.odometry");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("distance_sigma"), std::string::npos);
  }
}

TEST(RobotTest, IntegratesOdometryAlongTheHeading) {
  Robot r({1.0, 1.0, 0.0}, 0.6, 0.0);
  r.ApplyOdometry({1.0, 3.14159265358979323846 / 2, false});  // drive 1 m east, then turn left
  r.ApplyOdometry({2.0, 0.0, true});                          // drive 2 m north, bumped
  EXPECT_NEAR(r.Estimate().x, 2.0, 1e-12);
  EXPECT_NEAR(r.Estimate().y, 3.0, 1e-12);
  EXPECT_EQ(r.Bumps(), 1);
  EXPECT_DOUBLE_EQ(r.OdometryDistance(), 3.0);
  const Pose cam = r.EstimatedCameraPose();
  EXPECT_DOUBLE_EQ(cam.position.z(), 0.6);
  EXPECT_NEAR(cam.yaw, 3.14159265358979323846 / 2, 1e-12);
}

}  // namespace
}  // namespace ceilsim
