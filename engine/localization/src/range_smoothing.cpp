#include "ceilsim/localization/range_smoothing.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {

void RangeSmoothingOptions::Validate(const std::string& what) const {
  if (radius_px < 0 || radius_px > 50)
    throw InputError(what + ".smooth_radius_px = " + std::to_string(radius_px) + " not in 0..50");
  auto check = [&](const char* field, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " must be >= 0");
  };
  check("smooth_tolerance_steps", tolerance_steps);
  check("depth_quant_coefficient", quant_coefficient);
  check("depth_sigma_a", sigma_a);
  check("depth_sigma_b", sigma_b);
  check("depth_sigma_c", sigma_c);
}

ImageF SmoothRange(const ImageF& range, const RangeSmoothingOptions& o) {
  const int R = o.radius_px, W = range.width, H = range.height;
  if (R == 0) return range;
  auto tolerance = [&](float r) {
    const double d = std::max(double(r), 0.0) - o.sigma_c;
    const double sigma = o.sigma_a + o.sigma_b * d * d;
    return float(o.tolerance_steps * o.quant_coefficient * double(r) * double(r) + 3.0 * sigma);
  };
  ImageF rows = range, out = range;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const float c = range.at(u, v);
      if (!(c > 0.0f)) continue;
      const float tol = tolerance(c);
      double sum = 0.0;
      int n = 0;
      for (int d = std::max(0, u - R); d <= std::min(W - 1, u + R); ++d) {
        const float x = range.at(d, v);
        if (x > 0.0f && std::abs(x - c) <= tol) sum += x, ++n;
      }
      rows.at(u, v) = float(sum / n);
    }
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      if (!(range.at(u, v) > 0.0f)) continue;
      const float c = rows.at(u, v);
      const float tol = tolerance(c);
      double sum = 0.0;
      int n = 0;
      for (int d = std::max(0, v - R); d <= std::min(H - 1, v + R); ++d) {
        const float x = rows.at(u, d);
        if (range.at(u, d) > 0.0f && std::abs(x - c) <= tol) sum += x, ++n;
      }
      out.at(u, v) = float(sum / n);
    }
  return out;
}

}  // namespace ceilsim::localization
