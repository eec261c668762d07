#include "ceilsim/localization/frame_to_frame.h"

#include <gtest/gtest.h>

#include "ceilsim/core/pose.h"
#include "ceilsim/localization/se3.h"
#include "synthetic_scene.h"

namespace ceilsim::localization {
namespace {

TEST(FrameToFrameTest, RecoversTheMotionBetweenTwoScansAndAdaptsTheThreshold) {
  const auto scene = test::MakeCornerScene(0.02).points;
  // Frame 0 at the scene origin; frame 1 moved by 0.15 m and 3 deg of yaw (T(0 <- 1)).
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = Eigen::AngleAxisd(Deg2Rad(3.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  motion.translation() = Eigen::Vector3d(0.12, 0.09, 0.0);
  FrameToFrameOptions o;
  o.threshold.max_range = 5.0;
  FrameToFrame f2f(o);
  const FrameToFrameStep first = f2f.Add(scene, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(first.accepted);
  EXPECT_EQ(first.reason, "first frame");
  EXPECT_TRUE(f2f.has_previous());
  // Guess: no motion (as constant velocity from rest would predict).
  const FrameToFrameStep step = f2f.Add(test::InFrame(scene, motion), Eigen::Isometry3d::Identity());
  ASSERT_TRUE(step.accepted) << step.reason;
  const PoseError e = ComparePoses(step.motion, motion);
  EXPECT_LT(e.translation, 1e-3);
  EXPECT_LT(e.rotation, Deg2Rad(0.05));
  // Deviation from the guess = the motion itself: 0.15 m + 2 * 5 m * sin(1.5 deg) = 0.4118 m.
  ASSERT_EQ(f2f.threshold().samples(), 1u);
  EXPECT_NEAR(f2f.threshold().ComputeThreshold(), 0.15 + 10.0 * std::sin(Deg2Rad(1.5)), 1e-3);
}

TEST(FrameToFrameTest, KeepsTheGuessWhenTheScanIsUnrelated) {
  FrameToFrame f2f;
  f2f.Add(test::MakeCornerScene(0.05).points, Eigen::Isometry3d::Identity());
  std::vector<Eigen::Vector3d> line;  // a lone 5 m pole 3 m away: nothing to match
  for (int i = 0; i < 200; ++i) line.emplace_back(6.0, 6.0, 0.025 * i);
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation().x() = 0.2;
  const FrameToFrameStep step = f2f.Add(line, guess);
  EXPECT_FALSE(step.accepted);
  EXPECT_TRUE(step.motion.isApprox(guess, 0.0));
  EXPECT_EQ(f2f.threshold().samples(), 0u);
}

}  // namespace
}  // namespace ceilsim::localization
