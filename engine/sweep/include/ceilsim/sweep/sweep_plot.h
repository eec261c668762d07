#pragma once
// A small scatter plot for sweeps: a dot per run, a line through each series' means, axes with
// ticks and stb_easy_font labels, drawn into an RGB image and encoded as PNG (stb_image_write).
#include <string>
#include <vector>

#include "ceilsim/core/canvas.h"
#include "ceilsim/core/image.h"

namespace ceilsim::sweep {

using ceilsim::Rgb;

struct PlotSeries {
  std::string label;
  std::vector<std::pair<double, double>> dots;  // (x, y) of each run
  std::vector<std::pair<double, double>> mean;  // (x, mean y), drawn as a line in x order
};

struct PlotData {
  std::string title, x_label, y_label;
  // Categorical x (values that are not numbers): x = 0, 1, ... with these labels; empty = a
  // numeric axis.
  std::vector<std::string> x_categories;
  std::vector<PlotSeries> series;
};

// Data to pixels: the data range (padded by 5 %, at least +-0.5 for a single value) into the
// plot area; pixel centres are rounded.
struct PlotFrame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  int left = 0, right = 0, top = 0, bottom = 0;
  int X(double x) const;
  int Y(double y) const;
};
PlotFrame FrameOf(const PlotData& d, int width, int height);

// Series colours, in order (the first series is blue).
Rgb SeriesColor(size_t i);

Image<Rgb> DrawPlot(const PlotData& d, int width = 560, int height = 360);
std::string EncodePng(const Image<Rgb>& img);

}  // namespace ceilsim::sweep
