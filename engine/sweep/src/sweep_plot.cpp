#include "ceilsim/sweep/sweep_plot.h"

#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ceilsim::sweep {
namespace {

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
  Canvas cv(img);
  const Rgb black{0, 0, 0}, grid{225, 225, 225};
  const PlotFrame f = FrameOf(d, width, height);
  // y ticks and grid lines
  const double ys = NiceStep(f.y1 - f.y0, 6);
  for (double y = std::ceil(f.y0 / ys) * ys; y <= f.y1; y += ys) {
    const int py = f.Y(y);
    cv.Line(f.left, py, f.right, py, grid);
    cv.Line(f.left - 4, py, f.left, py, black);
    cv.Text(f.left - 8 - Canvas::TextWidth(Tick(y)), py - 3, Tick(y), black);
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
    cv.Text(px - Canvas::TextWidth(label) / 2, f.bottom + 8, label, black);
  }
  cv.Line(f.left, f.top, f.left, f.bottom, black);
  cv.Line(f.left, f.bottom, f.right, f.bottom, black);
  cv.Text((f.left + f.right - Canvas::TextWidth(d.x_label)) / 2, f.bottom + 24, d.x_label, black);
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
