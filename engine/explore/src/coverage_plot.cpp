#include "ceilsim/explore/coverage_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"

namespace ceilsim {

Image<Rgb> DrawCoveragePlot(const std::vector<CoverageSample>& samples, const std::string& title,
                            int width, int height) {
  Image<Rgb> img(width, height, Rgb{255, 255, 255});
  Canvas cv(img);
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
