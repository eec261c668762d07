#include "ceilsim/localization/range_smoothing.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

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
// the tolerance of its own (summed in increasing pixel order, in double). Each output row is
// formed tap by tap (offset -R..R) over the whole row, so the inner loops run along memory
// without branches and vectorize; every pixel still adds its taps in increasing pixel order
// (a tap that does not count adds 0.0, which leaves a sum of positive ranges unchanged), so
// the bytes are those of the pixel loop (RangeSmoothing.SameBytesAsThePixelLoopForAnyThreadCount).
template <typename Tolerance>
void BoxPass(const ImageF& src, const ImageF& range, int R, bool rows, int threads,
             Tolerance tolerance, ImageF* out) {
  const int W = src.width, H = src.height;
  *out = src;
  const float* s = src.data.data();
  const float* valid = range.data.data();
  float* o = out->data.data();
  parallel::ForEachChunk(size_t(H), kRowsPerChunk, threads, [&](size_t, size_t begin, size_t end) {
    const size_t width = size_t(W);
    std::vector<float> centre(width), tol(width), tap(width);
    std::vector<double> sum(width);
    std::vector<int> count(width);
    for (int v = int(begin); v < int(end); ++v) {
      const size_t row = size_t(v) * size_t(W);
      for (int u = 0; u < W; ++u) {
        centre[size_t(u)] = s[row + size_t(u)];
        tol[size_t(u)] = tolerance(centre[size_t(u)]);
      }
      std::fill(sum.begin(), sum.end(), 0.0);
      std::fill(count.begin(), count.end(), 0);
      for (int d = -R; d <= R; ++d) {
        // The tap at offset d of every pixel u that has one: src at (u + d, v) along rows, at
        // (u, v + d) along columns.
        int u0 = 0, u1 = W;
        ptrdiff_t shift = d;
        if (rows) {
          u0 = std::max(0, -d);
          u1 = std::min(W, W - d);
        } else {
          if (v + d < 0 || v + d >= H) continue;
          shift = ptrdiff_t(d) * W;
        }
        const float* xs = s + (ptrdiff_t(row) + shift + u0);
        const float* vs = valid + (ptrdiff_t(row) + shift + u0);
        const float* cs = centre.data() + u0;
        const float* ts = tol.data() + u0;
        float* taps = tap.data() + u0;
        int* ns = count.data() + u0;
        const int n = u1 - u0;
        // Two plain loops the compiler vectorizes: the taps that count (float), then their sum
        // in double, in the same order as ever.
        for (int i = 0; i < n; ++i) {
          const bool ok = (vs[i] > 0.0f) & (std::abs(xs[i] - cs[i]) <= ts[i]);
          taps[i] = ok ? xs[i] : 0.0f;
          ns[i] += ok ? 1 : 0;
        }
        double* sums = sum.data() + u0;
        for (int i = 0; i < n; ++i) sums[i] += double(taps[i]);
      }
      for (int u = 0; u < W; ++u)
        if (valid[row + size_t(u)] > 0.0f)
          o[row + size_t(u)] = float(sum[size_t(u)] / count[size_t(u)]);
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
