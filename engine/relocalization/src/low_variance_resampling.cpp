#include "ceilsim/relocalization/low_variance_resampling.h"

#include <cassert>

namespace ceilsim::relocalization {

std::vector<size_t> LowVarianceResample(const std::vector<double>& weights, size_t count,
                                        double u01) {
  assert(!weights.empty());
  double total = 0.0;
  for (double w : weights) total += w;
  assert(total > 0);
  std::vector<size_t> out;
  out.reserve(count);
  const double step = total / double(count);
  double r = u01 * step, c = weights[0];
  size_t i = 0;
  for (size_t m = 0; m < count; ++m) {
    const double u = r + double(m) * step;
    while (u > c && i + 1 < weights.size()) c += weights[++i];
    out.push_back(i);
  }
  return out;
}

}  // namespace ceilsim::relocalization
