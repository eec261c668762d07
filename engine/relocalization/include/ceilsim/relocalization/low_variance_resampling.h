#pragma once
// Low-variance (systematic) resampling (Thrun, Burgard & Fox, Probabilistic Robotics, Table 4.4):
// one random offset r in [0, 1/M), then the M pointers r + m/M walk the cumulative weights. A
// sample of weight w is drawn floor(M w) or ceil(M w) times, so the proportions are kept.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ceilsim::relocalization {

// Indices of the drawn samples (ascending). `weights` need not be normalised; they must be >= 0
// with a positive sum. `u01` is the one uniform draw in [0, 1).
std::vector<size_t> LowVarianceResample(const std::vector<double>& weights, size_t count,
                                        double u01);

}  // namespace ceilsim::relocalization
