// Range smoothing before registration (engine/localization/range_smoothing.h), on one-row
// images worked out by hand.
#include "ceilsim/localization/range_smoothing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

ImageF Row(std::initializer_list<float> values) {
  ImageF im(int(values.size()), 1);
  int u = 0;
  for (float v : values) im.at(u++, 0) = v;
  return im;
}

TEST(RangeSmoothing, TerraceEdgeBecomesASlope) {
  // Two terraces 2 cm apart at 2 m (a quantisation step there is 0.00285 * 4 = 1.14 cm; the
  // tolerance 1.5 steps + 3 sigma(2 m) = 0.0171 + 0.0182 = 0.0353 m takes both). Radius 2:
  // pixel 4 averages u = 2..6, three at 2.00 and two at 2.02: 2.008; pixel 5 two and three:
  // 2.012; pixels 0 and 9 (windows 0..2, 7..9) keep their own level.
  const ImageF in = Row({2.00f, 2.00f, 2.00f, 2.00f, 2.00f, 2.02f, 2.02f, 2.02f, 2.02f, 2.02f});
  RangeSmoothingOptions o;
  o.radius_px = 2;
  const ImageF out = SmoothRange(in, o);
  EXPECT_NEAR(out.at(0, 0), 2.000, 1e-6);
  EXPECT_NEAR(out.at(3, 0), 2.004, 1e-6);
  EXPECT_NEAR(out.at(4, 0), 2.008, 1e-6);
  EXPECT_NEAR(out.at(5, 0), 2.012, 1e-6);
  EXPECT_NEAR(out.at(6, 0), 2.016, 1e-6);
  EXPECT_NEAR(out.at(9, 0), 2.020, 1e-6);
}

TEST(RangeSmoothing, DepthDiscontinuityAndNoDataStay) {
  // A 1 m jump is far outside the tolerance: both sides unchanged. A pixel without data (0)
  // stays 0 and does not pull its neighbours.
  const ImageF in = Row({2.0f, 2.0f, 0.0f, 2.0f, 2.0f, 3.0f, 3.0f, 3.0f});
  RangeSmoothingOptions o;
  o.radius_px = 3;
  const ImageF out = SmoothRange(in, o);
  for (int u = 0; u < 8; ++u) EXPECT_FLOAT_EQ(out.at(u, 0), in.at(u, 0)) << u;
}

TEST(RangeSmoothing, ColumnsToo) {
  // A 1 x 3 column 2.00, 2.03, 2.00 with radius 1: the middle becomes the mean 2.01, the ends
  // (two pixels each) 2.015.
  ImageF in(1, 3);
  in.at(0, 0) = 2.00f;
  in.at(0, 1) = 2.03f;
  in.at(0, 2) = 2.00f;
  RangeSmoothingOptions o;
  o.radius_px = 1;
  const ImageF out = SmoothRange(in, o);
  EXPECT_NEAR(out.at(0, 0), 2.015, 1e-6);
  EXPECT_NEAR(out.at(0, 1), 2.010, 1e-6);
  EXPECT_NEAR(out.at(0, 2), 2.015, 1e-6);
  o.radius_px = 0;  // off: a copy
  EXPECT_EQ(SmoothRange(in, o).data, in.data);
}

// The filter as first written (one pixel at a time through Image::at, one thread): the
// definition the threaded, pointer-walking SmoothRange must reproduce bit for bit.
ImageF ReferencePass(const ImageF& src, const ImageF& range, int R, bool rows,
                     const RangeSmoothingOptions& o) {
  auto tolerance = [&](float r) {
    const double d = std::max(double(r), 0.0) - o.sigma_c;
    const double sigma = o.sigma_a + o.sigma_b * d * d;
    return float(o.tolerance_steps * o.quant_coefficient * double(r) * double(r) + 3.0 * sigma);
  };
  ImageF out = src;
  for (int v = 0; v < src.height; ++v)
    for (int u = 0; u < src.width; ++u) {
      if (!(range.at(u, v) > 0.0f)) continue;
      const float c = src.at(u, v), tol = tolerance(c);
      const int at = rows ? u : v, last = rows ? src.width - 1 : src.height - 1;
      double sum = 0.0;
      int n = 0;
      for (int d = std::max(0, at - R); d <= std::min(last, at + R); ++d) {
        const float x = rows ? src.at(d, v) : src.at(u, d);
        if ((rows ? range.at(d, v) : range.at(u, d)) > 0.0f && std::abs(x - c) <= tol)
          sum += x, ++n;
      }
      out.at(u, v) = float(sum / n);
    }
  return out;
}

TEST(RangeSmoothing, SameBytesAsThePixelLoopForAnyThreadCount) {
  // A 97 x 61 image (not a multiple of the 16-row chunks): quantised slopes at 1-6 m, holes
  // (0) and a few NaN pixels, depth jumps between blocks.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-0.01f, 0.01f);
  ImageF in(97, 61);
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      const float z = 1.0f + 0.05f * float(u) + (v > 30 ? 1.5f : 0.0f) + jitter(rng);
      const float step = 0.00285f * z * z;
      in.at(u, v) = step * std::round(z / step);
      if ((u * 7 + v * 3) % 23 == 0) in.at(u, v) = 0.0f;
    }
  in.at(5, 5) = std::nanf("");
  RangeSmoothingOptions o;
  for (int R : {1, 3, 5}) {
    o.radius_px = R;
    const ImageF want = ReferencePass(ReferencePass(in, in, R, true, o), in, R, false, o);
    for (int threads : {1, 2, 3}) {
      o.threads = threads;
      const ImageF got = SmoothRange(in, o);
      ASSERT_EQ(got.data.size(), want.data.size());
      for (size_t i = 0; i < want.data.size(); ++i) {
        if (std::isnan(want.data[i])) {
          EXPECT_TRUE(std::isnan(got.data[i])) << i;
          continue;
        }
        ASSERT_EQ(got.data[i], want.data[i]) << "R " << R << " threads " << threads << " at " << i;
      }
    }
  }
  o.threads = 0;
  EXPECT_THROW(o.Validate("localization"), InputError);
}

TEST(RangeSmoothing, BadOptionsAreNamed) {
  RangeSmoothingOptions o;
  o.radius_px = -1;
  try {
    o.Validate("localization");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("localization.smooth_radius_px = -1"), std::string::npos);
  }
  o = RangeSmoothingOptions();
  o.tolerance_steps = -2;
  EXPECT_THROW(o.Validate("localization"), InputError);
}

}  // namespace
}  // namespace ceilsim::localization
