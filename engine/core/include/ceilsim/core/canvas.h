#pragma once
// A small RGB canvas for the plots ceilsim writes (exploration coverage, sweeps): clipped pixels,
// filled rectangles, thick Bresenham lines, dots and stb_easy_font text.
#include <string>

#include "ceilsim/core/image.h"

namespace ceilsim {

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

class Canvas {
 public:
  explicit Canvas(Image<Rgb>& img) : img_(img) {}
  // Pixels outside the image are dropped.
  void Put(int x, int y, Rgb c);
  void Rect(int x0, int y0, int x1, int y1, Rgb c);  // [x0, x1) x [y0, y1)
  // Bresenham line, `thick` pixels wide.
  void Line(int x0, int y0, int x1, int y1, Rgb c, int thick = 1);
  void Dot(int x, int y, Rgb c);  // a disc of radius 3
  // stb_easy_font text, its top-left at (x, y), 7 px high a line.
  void Text(int x, int y, const std::string& s, Rgb c);
  static int TextWidth(const std::string& s);

 private:
  Image<Rgb>& img_;
};

// A tick step of 1, 2 or 5 times a power of ten giving at most `ticks` steps over `range`.
double NiceStep(double range, int ticks);

}  // namespace ceilsim
