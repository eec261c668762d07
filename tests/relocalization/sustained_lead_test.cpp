#include "ceilsim/relocalization/sustained_lead.h"

#include <gtest/gtest.h>

#include "ceilsim/core/pose.h"

namespace ceilsim::relocalization {
namespace {

// Margins 0.05 (at once) and 0.03 (two consecutive frames); distinct beyond 0.5 m or 20 deg.
TEST(SustainedLeadTest, ALeadOfTheUniqueMarginSettlesAtOnce) {
  SustainedLead s;
  EXPECT_TRUE(s.Observe({1.0, 2.0, 0.0}, 0.051));
  EXPECT_FALSE(s.held());
  EXPECT_FALSE(SustainedLead().Observe({1.0, 2.0, 0.0}, 0.049));
}

TEST(SustainedLeadTest, TheSamePlaceLeadingTwiceBySustainedMarginSettles) {
  SustainedLead s;
  EXPECT_FALSE(s.Observe({1.0, 2.0, 0.0}, 0.035));             // one frame: not yet
  s.Move(0.0, Deg2Rad(36.0));                                  // the robot turns in place
  EXPECT_TRUE(s.Observe({1.02, 2.01, Deg2Rad(37.0)}, 0.031));  // same place: 0.022 m, 1 deg
  EXPECT_TRUE(s.held());
  EXPECT_EQ(s.frames(), 2);
}

TEST(SustainedLeadTest, ASmallLeadOrAnotherPlaceDoesNotSettle) {
  {
    SustainedLead s;  // the previous lead was below 0.03
    s.Observe({1.0, 2.0, 0.0}, 0.029);
    s.Move(0.0, Deg2Rad(36.0));
    EXPECT_FALSE(s.Observe({1.0, 2.0, Deg2Rad(36.0)}, 0.04));
  }
  {
    SustainedLead s;  // this one is below 0.03
    s.Observe({1.0, 2.0, 0.0}, 0.04);
    s.Move(0.0, Deg2Rad(36.0));
    EXPECT_FALSE(s.Observe({1.0, 2.0, Deg2Rad(36.0)}, 0.029));
  }
  {
    SustainedLead s;  // the odometry said 36 deg, the best turned by 60: another place
    s.Observe({1.0, 2.0, 0.0}, 0.04);
    s.Move(0.0, Deg2Rad(36.0));
    EXPECT_FALSE(s.Observe({1.0, 2.0, Deg2Rad(60.0)}, 0.04));
    EXPECT_EQ(s.frames(), 1);
  }
  {
    SustainedLead s;  // 0.6 m away (the room's mirror image is metres away; this is enough)
    s.Observe({1.0, 2.0, 0.0}, 0.04);
    EXPECT_FALSE(s.Observe({1.6, 2.0, 0.0}, 0.04));
  }
  {
    SustainedLead s;  // driving 1 m along +x moves the leader there: the same place
    s.Observe({1.0, 2.0, 0.0}, 0.04);
    s.Move(1.0, 0.0);
    EXPECT_TRUE(s.Observe({2.0, 2.0, 0.0}, 0.04));
    s.Reset();
    EXPECT_FALSE(s.Observe({2.0, 2.0, 0.0}, 0.04));  // a new search starts over
  }
}

}  // namespace
}  // namespace ceilsim::relocalization
