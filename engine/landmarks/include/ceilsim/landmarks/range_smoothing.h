#pragma once
// Edge-preserving smoothing of a RANGE image before detection (the report's first proposed
// improvement). Invalid pixels (0) are ignored and stay invalid.
#include <string>

#include "ceilsim/core/image.h"

namespace ceilsim {

enum class Smoothing { kNone, kMedian, kGaussian };
Smoothing ParseSmoothing(const std::string& text, const std::string& what);
const char* ToString(Smoothing s);

struct SmoothingOptions {
  Smoothing method = Smoothing::kNone;
  int size = 3;            // odd window side in pixels, 3..15
  double sigma = 1.0;      // pixels, kGaussian only
  double max_jump = 0.0;   // m: neighbours further than this from the centre's range are
                           // ignored (keeps depth discontinuities sharp); 0 = off
  void Validate(const std::string& what) const;
};

// Median (of the valid pixels in the window) or normalised Gaussian (weights of valid pixels
// renormalised to 1). Returns a copy when method == kNone. Rows go to `threads` threads
// (0 = every core); the image does not depend on the count.
ImageF SmoothRange(const ImageF& range, const SmoothingOptions& options, int threads = 1);

}  // namespace ceilsim
