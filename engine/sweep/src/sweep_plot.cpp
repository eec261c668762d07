#include "ceilsim/sweep/sweep_plot.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ceilsim::sweep {
namespace {

struct Canvas {
  Image<Rgb>& img;
  void Put(int x, int y, Rgb c) {
    if (x >= 0 && y >= 0 && x < img.width && y < img.height) img.at(x, y) = c;
  }
  void Rect(int x0, int y0, int x1, int y1, Rgb c) {  // [x0, x1) x [y0, y1)
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) Put(x, y, c);
  }
  void Line(int x0, int y0, int x1, int y1, Rgb c, int thick = 1) {  // Bresenham
    const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1, dy = -std::abs(y1 - y0),
              sy = y0 < y1 ? 1 : -1;
    for (int err = dx + dy;;) {
      Rect(x0 - thick / 2, y0 - thick / 2, x0 - thick / 2 + thick, y0 - thick / 2 + thick, c);
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, x0 += sx;
      if (e2 <= dx) err += dx, y0 += sy;
    }
  }
  void Dot(int x, int y, Rgb c) {  // a disc of radius 3
    for (int v = -3; v <= 3; ++v)
      for (int u = -3; u <= 3; ++u)
        if (u * u + v * v <= 10) Put(x + u, y + v, c);
  }
  // stb_easy_font emits axis-aligned quads: 4 vertices of (x, y, z float, colour bytes).
  void Text(int x, int y, const std::string& s, Rgb c) {
    static char buf[60000];
    std::string t = s;
    const int quads = stb_easy_font_print(float(x), float(y), t.data(), nullptr, buf, sizeof buf);
    for (int q = 0; q < quads; ++q) {
      const float* v = reinterpret_cast<const float*>(buf + q * 64);
      Rect(int(v[0]), int(v[1]), int(v[8]), int(v[9]), c);
    }
  }
  static int Width(const std::string& s) {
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

void Range(double lo, double hi, double* a, double* b) {
  if (!(lo <= hi)) lo = 0, hi = 1;  // no finite data
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(lo))) {
    *a = lo - 0.5, *b = hi + 0.5;
  } else {
    *a = lo - 0.05 * (hi - lo), *b = hi + 0.05 * (hi - lo);
  }
}

std::string Tick(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
  return s;
}

}  // namespace

int PlotFrame::X(double x) const {
  return left + int(std::lround((x - x0) / (x1 - x0) * (right - left)));
}
int PlotFrame::Y(double y) const {
  return bottom - int(std::lround((y - y0) / (y1 - y0) * (bottom - top)));
}

PlotFrame FrameOf(const PlotData& d, int width, int height) {
  double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
  for (const PlotSeries& s : d.series)
    for (const auto& [x, y] : s.dots)
      if (std::isfinite(x) && std::isfinite(y))
        xl = std::min(xl, x), xh = std::max(xh, x), yl = std::min(yl, y), yh = std::max(yh, y);
  PlotFrame f;
  if (!d.x_categories.empty()) {
    f.x0 = -0.5, f.x1 = double(d.x_categories.size()) - 0.5;
  } else {
    Range(xl, xh, &f.x0, &f.x1);
  }
  Range(yl, yh, &f.y0, &f.y1);
  f.left = 70;
  f.right = width - (d.series.size() > 1 ? 170 : 20);
  f.top = 40;
  f.bottom = height - 45;
  return f;
}

Rgb SeriesColor(size_t i) {
  static const Rgb colors[] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                               {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127}};
  return colors[i % 8];
}

Image<Rgb> DrawPlot(const PlotData& d, int width, int height) {
  Image<Rgb> img(width, height, Rgb{255, 255, 255});
  Canvas cv{img};
  const Rgb black{0, 0, 0}, grid{225, 225, 225};
  const PlotFrame f = FrameOf(d, width, height);
  // y ticks and grid lines
  const double ys = NiceStep(f.y1 - f.y0, 6);
  for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1; y += ys) {
    const int py = f.Y(y);
    cv.Line(f.left, py, f.right, py, grid);
    cv.Line(f.left - 4, py, f.left, py, black);
    cv.Text(f.left - 8 - Canvas::Width(Tick(y)), py - 3, Tick(y), black);
  }
  // x ticks: one per category, or nice steps
  std::vector<std::pair<double, std::string>> xt;
  if (!d.x_categories.empty()) {
    for (size_t i = 0; i < d.x_categories.size(); ++i)
      xt.emplace_back(double(i), d.x_categories[i].substr(0, 14));
  } else {
    const double xs = NiceStep(f.x1 - f.x0, 6);
    for (double x = std::ceil(f.x0 / xs) * xs; x <= f.x1; x += xs) xt.emplace_back(x, Tick(x));
  }
  for (const auto& [x, label] : xt) {
    const int px = f.X(x);
    cv.Line(px, f.top, px, f.bottom, grid);
    cv.Line(px, f.bottom, px, f.bottom + 4, black);
    cv.Text(px - Canvas::Width(label) / 2, f.bottom + 8, label, black);
  }
  cv.Line(f.left, f.top, f.left, f.bottom, black);
  cv.Line(f.left, f.bottom, f.right, f.bottom, black);
  cv.Text((f.left + f.right - Canvas::Width(d.x_label)) / 2, f.bottom + 24, d.x_label, black);
  cv.Text(8, 8, d.title, black);
  cv.Text(8, 24, d.y_label, black);
  for (size_t i = 0; i < d.series.size(); ++i) {
    const PlotSeries& s = d.series[i];
    const Rgb c = SeriesColor(i);
    std::vector<std::pair<double, double>> m = s.mean;
    std::sort(m.begin(), m.end());
    for (size_t k = 1; k < m.size(); ++k)
      if (std::isfinite(m[k - 1].second) && std::isfinite(m[k].second))
        cv.Line(f.X(m[k - 1].first), f.Y(m[k - 1].second), f.X(m[k].first), f.Y(m[k].second), c, 2);
    for (const auto& [x, y] : s.dots)
      if (std::isfinite(x) && std::isfinite(y)) cv.Dot(f.X(x), f.Y(y), c);
    if (d.series.size() > 1) {  // legend on the right
      const int ly = f.top + 14 * int(i);
      cv.Rect(f.right + 12, ly, f.right + 22, ly + 8, c);
      cv.Text(f.right + 26, ly, s.label.substr(0, 22), black);
    }
  }
  return img;
}

std::string EncodePng(const Image<Rgb>& img) {
  static_assert(sizeof(Rgb) == 3);
  std::string out;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(size));
      },
      &out, img.width, img.height, 3, img.data.data(), img.width * 3);
  return out;
}

}  // namespace ceilsim::sweep
