#include "ceilsim/landmarks/range_smoothing.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ceilsim/core/error.h"

namespace ceilsim {

Smoothing ParseSmoothing(const std::string& text, const std::string& what) {
  if (text == "none") return Smoothing::kNone;
  if (text == "median") return Smoothing::kMedian;
  if (text == "gaussian") return Smoothing::kGaussian;
  throw InputError(what + ": smoothing '" + text + "' is not one of none, median, gaussian");
}

const char* ToString(Smoothing s) {
  switch (s) {
    case Smoothing::kNone: return "none";
    case Smoothing::kMedian: return "median";
    case Smoothing::kGaussian: return "gaussian";
  }
  return "?";
}

void SmoothingOptions::Validate(const std::string& what) const {
  if (size < 3 || size > 15 || size % 2 == 0)
    throw InputError(what + ": smoothing size = " + std::to_string(size) +
                     " is invalid (odd, 3..15 pixels)");
  if (!(sigma > 0.0) || !std::isfinite(sigma))
    throw InputError(what + ": smoothing sigma = " + std::to_string(sigma) +
                     " is invalid (> 0 pixels)");
  if (!(max_jump >= 0.0) || !std::isfinite(max_jump))
    throw InputError(what + ": smoothing max_jump = " + std::to_string(max_jump) +
                     " is invalid (>= 0 m)");
}

ImageF SmoothRange(const ImageF& range, const SmoothingOptions& options) {
  if (options.method == Smoothing::kNone) return range;
  const int half = options.size / 2;
  std::vector<double> kernel(size_t(options.size));
  for (int i = -half; i <= half; ++i)
    kernel[size_t(i + half)] = std::exp(-0.5 * i * i / (options.sigma * options.sigma));

  ImageF out(range.width, range.height, 0.0f);
  std::vector<float> window;
  window.reserve(size_t(options.size) * size_t(options.size));
  for (int row = 0; row < range.height; ++row) {
    for (int u = 0; u < range.width; ++u) {
      const float centre = range.at(u, row);
      if (!(centre > 0.0f)) continue;
      window.clear();
      double sum = 0.0, weight = 0.0;
      for (int dr = -half; dr <= half; ++dr) {
        const int r = row + dr;
        if (r < 0 || r >= range.height) continue;
        for (int du = -half; du <= half; ++du) {
          const int c = u + du;
          if (c < 0 || c >= range.width) continue;
          const float v = range.at(c, r);
          if (!(v > 0.0f)) continue;
          if (options.max_jump > 0.0 && std::abs(double(v) - double(centre)) > options.max_jump)
            continue;
          if (options.method == Smoothing::kMedian) {
            window.push_back(v);
          } else {
            const double w = kernel[size_t(dr + half)] * kernel[size_t(du + half)];
            sum += w * v;
            weight += w;
          }
        }
      }
      if (options.method == Smoothing::kMedian) {
        // Lower median for an even count, so the result is always one of the inputs.
        const auto mid = window.begin() + std::ptrdiff_t((window.size() - 1) / 2);
        std::nth_element(window.begin(), mid, window.end());
        out.at(u, row) = *mid;
      } else {
        out.at(u, row) = float(sum / weight);
      }
    }
  }
  return out;
}

}  // namespace ceilsim
