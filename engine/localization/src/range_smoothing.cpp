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

namespace {

// One box pass over `src` along rows (dx = 1) or columns (dx = 0): a pixel valid in `range`
// becomes the mean of the pixels valid in `range` within R whose value in `src` is within
// the tolerance of its own.
template <typename Tolerance>
ImageF BoxPass(const ImageF& src, const ImageF& range, int R, bool rows, Tolerance tolerance) {
  ImageF out = src;
  const int W = src.width, H = src.height;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      if (!(range.at(u, v) > 0.0f)) continue;
      const float c = src.at(u, v);
      const float tol = tolerance(c);
      const int at = rows ? u : v, last = rows ? W - 1 : H - 1;
      double sum = 0.0;
      int n = 0;
      for (int d = std::max(0, at - R); d <= std::min(last, at + R); ++d) {
        const int du = rows ? d : u, dv = rows ? v : d;
        const float x = src.at(du, dv);
        if (range.at(du, dv) > 0.0f && std::abs(x - c) <= tol) sum += x, ++n;
      }
      out.at(u, v) = float(sum / n);
    }
  return out;
}

}  // namespace

ImageF SmoothRange(const ImageF& range, const RangeSmoothingOptions& o) {
  const int R = o.radius_px;
  if (R == 0) return range;
  auto tolerance = [&](float r) {
    const double d = std::max(double(r), 0.0) - o.sigma_c;
    const double sigma = o.sigma_a + o.sigma_b * d * d;
    return float(o.tolerance_steps * o.quant_coefficient * double(r) * double(r) + 3.0 * sigma);
  };
  return BoxPass(BoxPass(range, range, R, true, tolerance), range, R, false, tolerance);
}

}  // namespace ceilsim::localization
