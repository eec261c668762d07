#include "ceilsim/relocalization/low_variance_resampling.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/random.h"

namespace ceilsim::relocalization {
namespace {

std::vector<int> Counts(const std::vector<size_t>& idx, size_t n) {
  std::vector<int> c(n, 0);
  for (size_t i : idx) ++c[i];
  return c;
}

TEST(LowVarianceResampleTest, IntegerShares) {
  // M w = 10, 20, 30, 40 exactly: offsets off the boundaries give exactly those counts.
  for (double u : {0.01, 0.37, 0.99}) {  // u = 0 puts pointers on the boundaries
    const std::vector<int> c = Counts(LowVarianceResample({0.1, 0.2, 0.3, 0.4}, 100, u), 4);
    EXPECT_EQ(c, (std::vector<int>{10, 20, 30, 40})) << u;
  }
}

TEST(LowVarianceResampleTest, KeepsProportionsWithinOneForSeededOffsets) {
  // Unnormalised weights 1 : 2 : 0 : 7 and 13 draws: counts are floor or ceil of 13 w / 10.
  const std::vector<double> w = {1, 2, 0, 7};
  Rng rng(42);
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<size_t> idx = LowVarianceResample(w, 13, rng.Uniform());
    ASSERT_EQ(idx.size(), 13u);
    const std::vector<int> c = Counts(idx, 4);
    for (size_t i = 0; i < 4; ++i) {
      const double expect = 13.0 * w[i] / 10.0;
      EXPECT_GE(c[i], int(std::floor(expect))) << i;
      EXPECT_LE(c[i], int(std::ceil(expect))) << i;
    }
    EXPECT_EQ(c[2], 0);  // a zero weight is never drawn
    for (size_t k = 1; k < idx.size(); ++k) EXPECT_LE(idx[k - 1], idx[k]);  // ascending
  }
}

}  // namespace
}  // namespace ceilsim::relocalization
