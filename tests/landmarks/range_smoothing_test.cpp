#include "ceilsim/landmarks/range_smoothing.h"

#include <gtest/gtest.h>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

ImageF Grid3x3() {
  ImageF im(3, 3);
  im.data = {1, 2, 0, 4, 5, 6, 7, 8, 9};
  return im;
}

TEST(RangeSmoothing, MedianIgnoresInvalidPixels) {
  SmoothingOptions o;
  o.method = Smoothing::kMedian;
  const ImageF out = SmoothRange(Grid3x3(), o);
  // Centre: valid {1,2,4,5,6,7,8,9}, lower median = 4th smallest = 5.
  EXPECT_EQ(out.at(1, 1), 5.0f);
  // Top-left: {1,2,4,5} -> 2. Top-right (0) stays invalid. Bottom-right: {5,6,8,9} -> 6.
  EXPECT_EQ(out.at(0, 0), 2.0f);
  EXPECT_EQ(out.at(2, 0), 0.0f);
  EXPECT_EQ(out.at(2, 2), 6.0f);
  // Top-middle: {1,2,4,5,6} -> 4.
  EXPECT_EQ(out.at(1, 0), 4.0f);
}

TEST(RangeSmoothing, GaussianKeepsPlanesAndRenormalisesAroundHoles) {
  ImageF ramp(9, 9);
  for (int row = 0; row < 9; ++row)
    for (int u = 0; u < 9; ++u) ramp.at(u, row) = float(2.0 + 0.1 * u + 0.05 * row);
  ramp.at(2, 2) = 0.0f;
  SmoothingOptions o;
  o.method = Smoothing::kGaussian;
  o.size = 5;
  o.sigma = 1.0;
  const ImageF out = SmoothRange(ramp, o);
  // Far from the hole and the border a symmetric kernel reproduces a linear ramp.
  EXPECT_NEAR(out.at(6, 6), 2.0 + 0.6 + 0.3, 1e-5);
  EXPECT_EQ(out.at(2, 2), 0.0f);
  // A constant image with a hole stays constant next to the hole.
  ImageF flat(5, 5, 3.0f);
  flat.at(2, 1) = 0.0f;
  const ImageF f2 = SmoothRange(flat, o);
  EXPECT_NEAR(f2.at(2, 2), 3.0, 1e-6);
  EXPECT_NEAR(f2.at(0, 0), 3.0, 1e-6);
}

TEST(RangeSmoothing, MaxJumpKeepsDepthStepsSharp) {
  ImageF step(8, 5);
  for (int row = 0; row < 5; ++row)
    for (int u = 0; u < 8; ++u) step.at(u, row) = u < 4 ? 1.0f : 3.0f;
  SmoothingOptions o;
  o.method = Smoothing::kGaussian;
  o.size = 5;
  const ImageF blurred = SmoothRange(step, o);
  EXPECT_GT(blurred.at(3, 2), 1.1f);  // without the gate the step is smeared
  o.max_jump = 0.5;
  for (Smoothing s : {Smoothing::kGaussian, Smoothing::kMedian}) {
    o.method = s;
    const ImageF sharp = SmoothRange(step, o);
    EXPECT_NEAR(sharp.at(3, 2), 1.0, 1e-6) << ToString(s);
    EXPECT_NEAR(sharp.at(4, 2), 3.0, 1e-6) << ToString(s);
  }
}

TEST(RangeSmoothing, ValidateAndParse) {
  SmoothingOptions o;
  o.size = 4;
  EXPECT_THROW(o.Validate("test"), InputError);
  o.size = 5;
  o.sigma = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  EXPECT_EQ(ParseSmoothing("median", "x"), Smoothing::kMedian);
  EXPECT_THROW(ParseSmoothing("box", "x"), InputError);
}

}  // namespace
}  // namespace ceilsim
