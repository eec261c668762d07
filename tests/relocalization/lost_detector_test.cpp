#include "ceilsim/relocalization/lost_detector.h"

#include <gtest/gtest.h>

#include "ceilsim/core/error.h"

namespace ceilsim::relocalization {
namespace {

TEST(LostDetectorTest, ThreeBadRegistrationsInARowMeanLost) {
  LostDetectorOptions o;  // fitness >= 0.3, RMSE <= 0.08 m, 3 frames
  LostDetector d(o);
  EXPECT_FALSE(d.Update(true, 0.9, 0.01).bad_frame);
  EXPECT_TRUE(d.Update(true, 0.1, 0.01).bad_frame);  // fitness collapses
  EXPECT_FALSE(d.Update(true, 0.9, 0.01).lost);      // a good frame clears the streak
  EXPECT_EQ(d.streak(), 0);
  EXPECT_FALSE(d.Update(true, 0.2, 0.01).lost);
  EXPECT_FALSE(d.Update(true, 0.9, 0.20).lost);  // residual grows: bad too
  EXPECT_FALSE(d.Update(false, 0.0, 0.0).lost);  // no registration: streak unchanged
  EXPECT_EQ(d.streak(), 2);
  const LostVerdict v = d.Update(true, 0.25, 0.01);
  EXPECT_TRUE(v.lost);
  EXPECT_EQ(v.streak, 3);
  EXPECT_EQ(v.reason, "fitness 0.25 < 0.30");
}

TEST(LostDetectorTest, JudgesOneResult) {
  const LostDetectorOptions o;
  EXPECT_EQ(JudgeRegistration(0.5, 0.1, o).reason, "inlier RMSE 0.100 m > 0.080 m");
  EXPECT_TRUE(JudgeRegistration(0.5, 0.05, o).reason.empty());
}

TEST(LostDetectorTest, BadOptionsNameTheField) {
  LostDetectorOptions o;
  o.frames = 0;
  try {
    LostDetector d(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("relocalization.lost.frames"), std::string::npos);
  }
}

}  // namespace
}  // namespace ceilsim::relocalization
