// The plot canvas: pixels worked out by hand.
#include "ceilsim/core/canvas.h"

#include <gtest/gtest.h>

namespace ceilsim {
namespace {

const Rgb kWhite{255, 255, 255}, kRed{255, 0, 0};

int Count(const Image<Rgb>& img, Rgb c) {
  int n = 0;
  for (const Rgb& p : img.data) n += p == c;
  return n;
}

TEST(CanvasTest, RectIsHalfOpenAndClipped) {
  Image<Rgb> img(10, 8, kWhite);
  Canvas cv(img);
  cv.Rect(2, 3, 5, 4, kRed);  // x 2..4, y 3
  EXPECT_EQ(Count(img, kRed), 3);
  EXPECT_EQ(img.at(2, 3), kRed);
  EXPECT_EQ(img.at(4, 3), kRed);
  EXPECT_EQ(img.at(5, 3), kWhite);
  cv.Rect(-5, -5, 1, 1, kRed);  // only (0, 0) is inside
  EXPECT_EQ(Count(img, kRed), 4);
  cv.Put(10, 0, kRed);  // outside: dropped
  cv.Put(0, -1, kRed);
  EXPECT_EQ(Count(img, kRed), 4);
}

TEST(CanvasTest, LineVisitsOnePixelPerColumnWhenShallow) {
  Image<Rgb> img(10, 8, kWhite);
  Canvas cv(img);
  cv.Line(0, 0, 4, 2, kRed);  // Bresenham: (0,0) (1,0)|(1,1) ... 5 pixels, ends included
  EXPECT_EQ(Count(img, kRed), 5);
  EXPECT_EQ(img.at(0, 0), kRed);
  EXPECT_EQ(img.at(2, 1), kRed);
  EXPECT_EQ(img.at(4, 2), kRed);
  Image<Rgb> thick(10, 8, kWhite);
  // A 3 x 3 square at each of x = 1..6: rows 3..5, columns 0..7.
  Canvas(thick).Line(1, 4, 6, 4, kRed, 3);
  EXPECT_EQ(Count(thick, kRed), 3 * 8);
}

TEST(CanvasTest, DotIsADiscOfRadiusThree) {
  Image<Rgb> img(20, 20, kWhite);
  Canvas(img).Dot(10, 10, kRed);
  // u^2 + v^2 <= 10 over -3..3: 1 + 4 * 2 (axes to 3) + ... = 37 pixels.
  int n = 0;
  for (int v = -3; v <= 3; ++v)
    for (int u = -3; u <= 3; ++u) n += u * u + v * v <= 10;
  EXPECT_EQ(n, 37);
  EXPECT_EQ(Count(img, kRed), 37);
  EXPECT_EQ(img.at(13, 11), kRed);    // 9 + 1
  EXPECT_EQ(img.at(13, 12), kWhite);  // 9 + 4
}

TEST(CanvasTest, TextDrawsInsideItsWidth) {
  Image<Rgb> img(60, 20, kWhite);
  Canvas cv(img);
  const int w = Canvas::TextWidth("42");
  EXPECT_GT(w, 6);
  EXPECT_LT(w, 20);
  cv.Text(5, 5, "42", kRed);
  EXPECT_GT(Count(img, kRed), 10);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y) == kRed) {
        EXPECT_GE(x, 5);
        EXPECT_LT(x, 5 + w);
        EXPECT_GE(y, 5);
      }
}

TEST(CanvasTest, NiceStepIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(7, 6), 2);       // raw 1.17
  EXPECT_DOUBLE_EQ(NiceStep(100, 8), 20);    // raw 12.5
  EXPECT_DOUBLE_EQ(NiceStep(0.3, 6), 0.05);  // raw 0.05
  EXPECT_DOUBLE_EQ(NiceStep(6, 6), 1);       // raw exactly 1
  EXPECT_DOUBLE_EQ(NiceStep(42, 6), 10);     // raw 7: 10, not 5
}

}  // namespace
}  // namespace ceilsim
