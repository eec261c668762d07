#include "ceilsim/landmarks/range_smoothing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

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

// A noisy image with holes and depth steps: ranges 1..4 m in blocks, +-2 cm noise, 15 % holes,
// repeated values (quantised to 1 cm on a third of the pixels, so windows hold ties).
ImageF NoisyImage(int W, int H, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-0.02f, 0.02f), unit(0.0f, 1.0f);
  ImageF im(W, H, 0.0f);
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u) {
      float r = 1.0f + float((u / 7 + row / 5) % 4) + noise(rng);
      if (unit(rng) < 0.33f) r = std::round(r * 100.0f) / 100.0f;
      im.at(u, row) = unit(rng) < 0.15f ? 0.0f : r;
    }
  return im;
}

// The definition: the valid pixels of the window (within max_jump of the centre), sorted,
// the lower middle one.
ImageF ReferenceMedian(const ImageF& in, const SmoothingOptions& o) {
  ImageF out(in.width, in.height, 0.0f);
  const int half = o.size / 2;
  for (int row = 0; row < in.height; ++row)
    for (int u = 0; u < in.width; ++u) {
      const float c = in.at(u, row);
      if (!(c > 0.0f)) continue;
      std::vector<float> w;
      for (int dr = -half; dr <= half; ++dr)
        for (int du = -half; du <= half; ++du) {
          const int x = u + du, y = row + dr;
          if (x < 0 || y < 0 || x >= in.width || y >= in.height) continue;
          const float v = in.at(x, y);
          if (v > 0.0f && !(o.max_jump > 0.0 && std::abs(double(v) - double(c)) > o.max_jump))
            w.push_back(v);
        }
      std::sort(w.begin(), w.end());
      out.at(u, row) = w[(w.size() - 1) / 2];
    }
  return out;
}

TEST(RangeSmoothing, MedianIsTheSortedWindowsLowerMiddleForAnyThreadCount) {
  // Sizes 3 (the 9-value network and the insertion sort), 5 (insertion sort up to 16 values,
  // nth_element above) and 7, with and without the jump test, 1 to 4 threads: every pixel
  // equals the sorted window's lower middle value exactly.
  const ImageF in = NoisyImage(101, 67, 7);
  for (int size : {3, 5, 7})
    for (double jump : {0.0, 0.1}) {
      SmoothingOptions o;
      o.method = Smoothing::kMedian;
      o.size = size;
      o.max_jump = jump;
      const ImageF want = ReferenceMedian(in, o);
      for (int threads : {1, 2, 3, 4}) {
        const ImageF got = SmoothRange(in, o, threads);
        ASSERT_EQ(got.data, want.data) << "size " << size << " jump " << jump << " threads " << threads;
      }
    }
}

TEST(RangeSmoothing, MedianOfNineNetworkOnEveryOrderOfNineValues) {
  // Paeth's network must give the middle value for every order of its inputs: all 9! = 362 880
  // permutations of 1..9 (median 5), then with ties (1,1,2,2,3,3,4,4,5: median 3).
  ImageF im(3, 3);
  SmoothingOptions o;
  o.method = Smoothing::kMedian;
  for (const std::vector<float>& values :
       {std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9}, std::vector<float>{1, 1, 2, 2, 3, 3, 4, 4, 5}}) {
    std::vector<float> p = values;
    const float want = values[4];
    long orders = 0;
    do {
      im.data = p;
      ASSERT_EQ(SmoothRange(im, o).at(1, 1), want);
      ++orders;
    } while (std::next_permutation(p.begin(), p.end()));
    EXPECT_EQ(orders, values[1] == 1 ? 22680 : 362880);  // 9! / 2^4 distinct orders with ties
  }
}

TEST(RangeSmoothing, GaussianSameBytesForAnyThreadCount) {
  const ImageF in = NoisyImage(83, 59, 3);
  SmoothingOptions o;
  o.method = Smoothing::kGaussian;
  o.size = 5;
  o.sigma = 1.3;
  o.max_jump = 0.1;
  const ImageF one = SmoothRange(in, o, 1);
  int changed = 0;
  for (size_t i = 0; i < in.data.size(); ++i) changed += one.data[i] != in.data[i];
  EXPECT_GT(changed, int(in.data.size()) / 2);  // it did smooth
  for (int threads : {2, 3, 4}) EXPECT_EQ(SmoothRange(in, o, threads).data, one.data);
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
