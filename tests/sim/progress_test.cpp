// The progress line of the long verbs (app/cli/progress.h), worked out by hand.
#include "cli/progress.h"

#include <gtest/gtest.h>

namespace ceilsim::cli {
namespace {

TEST(ProgressTest, RateAndTimeLeft) {
  // 120 of 718 frames in 15 s: 8.0 frames/s, 598 left -> 74.75 s -> 1:15.
  EXPECT_EQ(Progress::Line(120, 718, 15.0, "frames", false), "120/718 frames  8.0/s  1:15 left");
  EXPECT_EQ(Progress::Line(0, 10, 0.0, "frames", false), "0/10 frames  0.0/s  - left");
  EXPECT_EQ(Progress::Line(10, 10, 2.0, "frames", false), "10/10 frames  5.0/s  0:00 left");
}

TEST(ProgressTest, BarIsThirtyWide) {
  EXPECT_EQ(Progress::Line(5, 10, 1.0, "frames", true),
            "[###############...............] 5/10 frames  5.0/s  0:01 left");
  EXPECT_EQ(Progress::Line(0, 0, 1.0, "frames", true).substr(0, 32),
            "[" + std::string(30, '#') + "]");
}

TEST(ProgressTest, CapAndNote) {
  // Exploration: 600 of at most 6000 steps in 60 s: 10 steps/s, 5400 left -> 540 s -> 9:00.
  EXPECT_EQ(Progress::Line(600, 6000, 60.0, "steps", false, true, "coverage 41.0 %"),
            "600/6000 steps  10.0/s  at most 9:00 left  coverage 41.0 %");
  EXPECT_EQ(Progress::Line(0, 6000, 0.0, "steps", false, true), "0/6000 steps  0.0/s  - left");
  EXPECT_EQ(Progress::Line(3, 4, 3.0, "trials", false, false, "2 found"),
            "3/4 trials  1.0/s  0:01 left  2 found");
}

}  // namespace
}  // namespace ceilsim::cli
