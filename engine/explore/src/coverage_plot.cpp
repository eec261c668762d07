#include "ceilsim/explore/coverage_plot.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"

namespace ceilsim {
namespace {

struct Canvas {
  Image<Rgb>& img;
  void Put(int x, int y, Rgb c) {
    if (x >= 0 && y >= 0 && x < img.width && y < img.height) img.at(x, y) = c;
  }
  void Rect(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) Put(x, y, c);
  }
  // Bresenham line, `thick` pixels wide.
  void Line(int x0, int y0, int x1, int y1, Rgb c, int thick = 1) {
    const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1, dy = -std::abs(y1 - y0),
              sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
      Rect(x0 - thick / 2, y0 - thick / 2, x0 - thick / 2 + thick, y0 - thick / 2 + thick, c);
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }
  // stb_easy_font emits axis-aligned quads (4 vertices of x, y, z floats + 4 colour bytes).
  void Text(int x, int y, const std::string& s, Rgb c) {
    static char buf[60000];
    std::string t = s;
    const int quads = stb_easy_font_print(float(x), float(y), t.data(), nullptr, buf, sizeof buf);
    for (int q = 0; q < quads; ++q) {
      const float* v = reinterpret_cast<const float*>(buf + q * 64);
      Rect(int(v[0]), int(v[1]), int(v[8]), int(v[9]), c);
    }
  }
  static int TextWidth(const std::string& s) {
    std::string t = s;
    return stb_easy_font_width(t.data());
  }
};

double NiceStep(double range, int ticks) {
  const double raw = range / ticks, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

}  // namespace

Image<Rgb> DrawCoveragePlot(const std::vector<CoverageSample>& samples, const std::string& title,
                            int width, int height) {
  Image<Rgb> img(width, height, Rgb{255, 255, 255});
  Canvas cv{img};
  const Rgb black{0, 0, 0}, grid{220, 220, 220}, line{30, 90, 200};
  const int left = 60, right = width - 20, top = 30, bottom = height - 45;
  const double xmax = std::max(1, samples.empty() ? 1 : samples.back().step);
  auto X = [&](double s) { return left + int(std::lround((right - left) * s / xmax)); };
  auto Y = [&](double c) { return bottom - int(std::lround((bottom - top) * c)); };
  for (int k = 0; k <= 10; ++k) {  // y: 0..100 %, a grid line every 10 %, a label every 20 %
    const int y = Y(k / 10.0);
    cv.Line(left, y, right, y, grid);
    cv.Line(left - 4, y, left, y, black);
    if (k % 2 == 0) {
      const std::string l = std::to_string(k * 10) + "%";
      cv.Text(left - 8 - Canvas::TextWidth(l), y - 3, l, black);
    }
  }
  const double xs = NiceStep(xmax, 8);
  for (double s = 0; s <= xmax + 1e-9; s += xs) {
    const int x = X(s);
    cv.Line(x, top, x, bottom, grid);
    cv.Line(x, bottom, x, bottom + 4, black);
    char l[32];
    std::snprintf(l, sizeof l, "%g", s);
    cv.Text(x - Canvas::TextWidth(l) / 2, bottom + 8, l, black);
  }
  cv.Line(left, top, left, bottom, black);
  cv.Line(left, bottom, right, bottom, black);
  cv.Text((left + right - Canvas::TextWidth("step")) / 2, bottom + 24, "step", black);
  cv.Text(left, 10, title, black);
  for (size_t i = 1; i < samples.size(); ++i)
    cv.Line(X(samples[i - 1].step), Y(samples[i - 1].coverage), X(samples[i].step),
            Y(samples[i].coverage), line, 2);
  if (samples.size() == 1)
    cv.Rect(X(samples[0].step) - 2, Y(samples[0].coverage) - 2, X(samples[0].step) + 3,
            Y(samples[0].coverage) + 3, line);
  return img;
}

void WriteCoveragePlot(const std::string& path, const std::vector<CoverageSample>& samples,
                       const std::string& title) {
  const Image<Rgb> img = DrawCoveragePlot(samples, title);
  static_assert(sizeof(Rgb) == 3);
  WritePng8(path, img.width, img.height, 3, reinterpret_cast<const uint8_t*>(img.data.data()),
            img.width * 3);
}

}  // namespace ceilsim
