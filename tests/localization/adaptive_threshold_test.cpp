#include "ceilsim/localization/adaptive_threshold.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

Eigen::Isometry3d Shift(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = x;
  return T;
}

TEST(AdaptiveThresholdTest, ModelErrorIsChordAtMaxRangePlusShift) {
  Eigen::Isometry3d T = Shift(0.3);
  T.linear() = Eigen::AngleAxisd(2 * std::asin(0.02), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // 2 * 10 m * sin(theta / 2) = 0.4 m, plus 0.3 m.
  EXPECT_NEAR(ModelError(T, 10.0), 0.7, 1e-12);
}

TEST(AdaptiveThresholdTest, SigmaIsRmsOfSampledModelErrors) {
  AdaptiveThresholdOptions o;
  o.initial_threshold = 2.0;
  o.min_motion = 0.1;
  o.max_range = 10.0;
  AdaptiveThreshold t(o);
  EXPECT_EQ(t.ComputeThreshold(), 2.0);
  t.UpdateModelDeviation(Shift(0.05));  // below min_motion: not a sample
  EXPECT_EQ(t.samples(), 0u);
  EXPECT_EQ(t.ComputeThreshold(), 2.0);
  t.UpdateModelDeviation(Shift(0.3));
  EXPECT_NEAR(t.ComputeThreshold(), 0.3, 1e-15);
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = Eigen::AngleAxisd(2 * std::asin(0.02), Eigen::Vector3d::UnitX()).toRotationMatrix();
  t.UpdateModelDeviation(R);  // model error 0.4
  EXPECT_EQ(t.samples(), 2u);
  EXPECT_NEAR(t.ComputeThreshold(), std::sqrt((0.09 + 0.16) / 2), 1e-12);
  EXPECT_NEAR(t.CorrespondenceDistance(), 3 * std::sqrt(0.125), 1e-12);
  EXPECT_NEAR(t.KernelScale(), std::sqrt(0.125) / 3, 1e-12);
}

TEST(AdaptiveThresholdTest, OptionsAreValidated) {
  AdaptiveThresholdOptions o;
  o.max_range = 0;
  EXPECT_THROW(AdaptiveThreshold{o}, InputError);
}

}  // namespace
}  // namespace ceilsim::localization
