#include "ceilsim/landmarks/range_smoothing.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"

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

namespace {

// The median of 9 values by Paeth's 19 compare-exchanges (Graphics Gems, 1990, "Median
// finding on a 3x3 grid", as in Devillard's opt_med9): a selection network, exact for any
// input, without branches (min, max) where an insertion sort mispredicts on noisy ranges.
float Median9(float* p) {
  auto sort2 = [p](int a, int b) {
    const float lo = std::min(p[a], p[b]), hi = std::max(p[a], p[b]);
    p[a] = lo, p[b] = hi;
  };
  sort2(1, 2), sort2(4, 5), sort2(7, 8), sort2(0, 1), sort2(3, 4), sort2(6, 7);
  sort2(1, 2), sort2(4, 5), sort2(7, 8), sort2(0, 3), sort2(5, 8), sort2(4, 7);
  sort2(3, 6), sort2(1, 4), sort2(2, 5), sort2(4, 7), sort2(4, 2), sort2(6, 4);
  sort2(4, 2);
  return p[4];
}

// The lower median of window[0, n): the k-th smallest value is the same whichever way it is
// found, so this is the result of sorting the window.
float LowerMedian(std::vector<float>& window, size_t n) {
  if (n == 9) return Median9(window.data());
  const size_t mid = (n - 1) / 2;
  if (n <= 16) {
    for (size_t i = 1; i < n; ++i) {  // insertion sort
      const float v = window[i];
      size_t j = i;
      for (; j > 0 && window[j - 1] > v; --j) window[j] = window[j - 1];
      window[j] = v;
    }
  } else {
    std::nth_element(window.begin(), window.begin() + std::ptrdiff_t(mid),
                     window.begin() + std::ptrdiff_t(n));
  }
  return window[mid];
}

// Rows [row0, row1) of SmoothRange into out.
void SmoothRows(const ImageF& range, const SmoothingOptions& options,
                const std::vector<double>& kernel, int row0, int row1, ImageF* out) {
  const int W = range.width, H = range.height, half = options.size / 2;
  const bool median = options.method == Smoothing::kMedian;
  std::vector<float> window(size_t(options.size) * size_t(options.size));
  for (int row = row0; row < row1; ++row) {
    const int dr0 = std::max(-half, -row), dr1 = std::min(half, H - 1 - row);
    for (int u = 0; u < W; ++u) {
      const float centre = range.data[size_t(row) * size_t(W) + size_t(u)];
      if (!(centre > 0.0f)) continue;
      const int du0 = std::max(-half, -u), du1 = std::min(half, W - 1 - u);
      size_t n = 0;
      double sum = 0.0, weight = 0.0;
      for (int dr = dr0; dr <= dr1; ++dr) {
        const float* line = range.data.data() + size_t(row + dr) * size_t(W) + size_t(u);
        for (int du = du0; du <= du1; ++du) {
          const float v = line[du];
          if (!(v > 0.0f)) continue;
          if (options.max_jump > 0.0 && std::abs(double(v) - double(centre)) > options.max_jump)
            continue;
          if (median) {
            window[n++] = v;
          } else {
            const double w = kernel[size_t(dr + half)] * kernel[size_t(du + half)];
            sum += w * v;
            weight += w;
          }
        }
      }
      out->data[size_t(row) * size_t(W) + size_t(u)] =
          median ? LowerMedian(window, n) : float(sum / weight);
    }
  }
}

}  // namespace

ImageF SmoothRange(const ImageF& range, const SmoothingOptions& options, int threads) {
  if (options.method == Smoothing::kNone) return range;
  const int half = options.size / 2;
  std::vector<double> kernel(size_t(options.size));
  for (int i = -half; i <= half; ++i)
    kernel[size_t(i + half)] = std::exp(-0.5 * i * i / (options.sigma * options.sigma));
  ImageF out(range.width, range.height, 0.0f);
  // Rows are independent (each writes only its own pixels): the same image for any count.
  parallel::ForEachChunk(size_t(range.height), 8, parallel::ResolveThreads(threads),
                         [&](size_t, size_t row0, size_t row1) {
                           SmoothRows(range, options, kernel, int(row0), int(row1), &out);
                         });
  return out;
}

}  // namespace ceilsim
