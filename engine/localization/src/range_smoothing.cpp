#include "ceilsim/localization/range_smoothing.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"

namespace ceilsim::localization {

void RangeSmoothingOptions::Validate(const std::string& what) const {
  if (radius_px < 0 || radius_px > 50)
    throw InputError(what + ".smooth_radius_px = " + std::to_string(radius_px) + " not in 0..50");
  auto check = [&](const char* field, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " must be >= 0");
  };
  if (threads < 1 || threads > 256)
    throw InputError(what + ".smooth_threads = " + std::to_string(threads) + " not in 1..256");
  check("smooth_tolerance_steps", tolerance_steps);
  check("depth_quant_coefficient", quant_coefficient);
  check("depth_sigma_a", sigma_a);
  check("depth_sigma_b", sigma_b);
  check("depth_sigma_c", sigma_c);
}

namespace {

// Rows per chunk of the threaded passes: every output pixel depends only on the input, so the
// chunking changes nothing but who computes it.
constexpr size_t kRowsPerChunk = 16;

// One box pass over `src` along rows (rows = true) or columns: a pixel valid in `range`
// becomes the mean of the pixels valid in `range` within R whose value in `src` is within
// the tolerance of its own (summed in increasing pixel order, in double).
template <typename Tolerance>
void BoxPass(const ImageF& src, const ImageF& range, int R, bool rows, int threads,
             Tolerance tolerance, ImageF* out) {
  const int W = src.width, H = src.height;
  *out = src;
  const float* s = src.data.data();
  const float* valid = range.data.data();
  float* o = out->data.data();
  parallel::ForEachChunk(size_t(H), kRowsPerChunk, threads, [&](size_t, size_t begin, size_t end) {
    for (int v = int(begin); v < int(end); ++v) {
      const size_t row = size_t(v) * size_t(W);
      for (int u = 0; u < W; ++u) {
        if (!(valid[row + size_t(u)] > 0.0f)) continue;
        const float c = s[row + size_t(u)];
        const float tol = tolerance(c);
        double sum = 0.0;
        int n = 0;
        if (rows) {
          const int lo = std::max(0, u - R), hi = std::min(W - 1, u + R);
          for (int d = lo; d <= hi; ++d) {
            const float x = s[row + size_t(d)];
            if (valid[row + size_t(d)] > 0.0f && std::abs(x - c) <= tol) sum += x, ++n;
          }
        } else {
          const int lo = std::max(0, v - R), hi = std::min(H - 1, v + R);
          for (int d = lo; d <= hi; ++d) {
            const size_t at = size_t(d) * size_t(W) + size_t(u);
            const float x = s[at];
            if (valid[at] > 0.0f && std::abs(x - c) <= tol) sum += x, ++n;
          }
        }
        o[row + size_t(u)] = float(sum / n);
      }
    }
  });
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
  ImageF along_rows, out;
  BoxPass(range, range, R, true, o.threads, tolerance, &along_rows);
  BoxPass(along_rows, range, R, false, o.threads, tolerance, &out);
  return out;
}

}  // namespace ceilsim::localization
