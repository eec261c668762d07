#include <gtest/gtest.h>

#include "ceilsim/eval/landmark_score.h"

namespace ceilsim::eval {
namespace {

VisibleCorner Vertical(double x, double y) {
  VisibleCorner v;
  v.corner.bottom = {x, y, 0.0};
  v.corner.top = {x, y, 2.5};
  v.points = {v.corner.bottom};
  return v;
}

TEST(MatchLandmarks, HandCountedCase) {
  const std::vector<VisibleCorner> visible = {Vertical(0, 0), Vertical(4, 0)};
  const std::vector<Eigen::Vector3d> detected = {
      {0.05, 0.0, 1.0},  // 5 cm from corner A: TP
      {0.0, 0.02, 3.0},  // 0.5 m above A's top end: FP
      {2.0, 0.0, 1.0},   // between the corners: FP
      {0.0, 0.08, 0.2},  // 8 cm from A: TP (A again)
  };
  const LandmarkScore s = MatchLandmarks(detected, visible, 0.1);
  EXPECT_EQ(s.true_positives, 2u);
  EXPECT_EQ(s.false_positives, 2u);
  EXPECT_EQ(s.matched_corners, 1u);
  EXPECT_EQ(s.false_negatives, 1u);  // corner B has no detection
  EXPECT_EQ(s.visible, 2u);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  // 6 cm keeps the 5 cm detection and loses the 8 cm one; 4.9 cm loses both.
  EXPECT_EQ(MatchLandmarks(detected, visible, 0.06).true_positives, 1u);
  EXPECT_EQ(MatchLandmarks(detected, visible, 0.049).true_positives, 0u);
  EXPECT_EQ(MatchLandmarks(detected, visible, 0.049).false_negatives, 2u);
}

TEST(MatchLandmarks, EmptyInputs) {
  const LandmarkScore none = MatchLandmarks({}, {Vertical(0, 0)}, 0.1);
  EXPECT_EQ(none.false_negatives, 1u);
  EXPECT_DOUBLE_EQ(none.precision, 0.0);
  EXPECT_DOUBLE_EQ(none.recall, 0.0);
  const LandmarkScore nothing_visible = MatchLandmarks({{1, 1, 1}}, {}, 0.1);
  EXPECT_EQ(nothing_visible.false_positives, 1u);
  EXPECT_DOUBLE_EQ(nothing_visible.recall, 0.0);
}

}  // namespace
}  // namespace ceilsim::eval
