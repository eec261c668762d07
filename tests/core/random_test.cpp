#include "ceilsim/core/random.h"

#include <gtest/gtest.h>

namespace ceilsim {
namespace {

TEST(RandomTest, CounterDrawsAreReproducibleAndIndependentOfOrder) {
  EXPECT_EQ(Hash3(1, 2, 3), Hash3(1, 2, 3));
  EXPECT_NE(Hash3(1, 2, 3), Hash3(1, 2, 4));
  EXPECT_NE(Hash3(1, 2, 3), Hash3(2, 2, 3));
}

TEST(RandomTest, GaussianMomentsAndUniformRange) {
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double g = Gaussian(42, 0, uint64_t(i));
    s += g;
    s2 += g * g;
    const double u = Uniform01(42, 1, uint64_t(i));
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
}

}  // namespace
}  // namespace ceilsim
