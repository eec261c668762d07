#include "ceilsim/relocalization/likelihood_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ceilsim/core/error.h"

namespace ceilsim::relocalization {
namespace {

TEST(DistanceTransform1DTest, SquaredDistanceToTheNearestZero) {
  const double inf = 1e20;
  const std::vector<double> d = DistanceTransform1D({inf, 0, inf, inf, inf, 0, inf});
  const std::vector<double> want = {1, 0, 1, 4, 1, 0, 1};
  ASSERT_EQ(d.size(), want.size());
  for (size_t i = 0; i < d.size(); ++i) EXPECT_DOUBLE_EQ(d[i], want[i]) << i;
}

TEST(DistanceTransform1DTest, KeepsAnOffsetFunction) {
  // f = (0, 5, 5): d(2) = min(4 + 0, 0 + 5, 1 + 5) = 4; d(1) = min(1, 5, 6) = 1.
  const std::vector<double> d = DistanceTransform1D({0, 5, 5});
  EXPECT_DOUBLE_EQ(d[0], 0);
  EXPECT_DOUBLE_EQ(d[1], 1);
  EXPECT_DOUBLE_EQ(d[2], 4);
}

// Two obstacle points at cell centres of a 0.1 m grid: (0.05, 0.05) and (1.05, 0.05).
LikelihoodField TwoPoints() {
  LikelihoodFieldOptions o;
  o.resolution = 0.1;
  o.sigma_hit = 0.2;
  o.z_hit = 1.0;
  o.z_rand = 0.05;
  o.padding = 0.5;
  return LikelihoodField({{0.05, 0.05}, {1.05, 0.05}}, o);
}

TEST(LikelihoodFieldTest, DistancesOnAHandMadeMap) {
  const LikelihoodField f = TwoPoints();
  // Grid from (-0.5, -0.5): 0.5 m padding on a 0.1 m lattice.
  EXPECT_NEAR(f.origin().x(), -0.5, 1e-12);
  EXPECT_NEAR(f.origin().y(), -0.5, 1e-12);
  EXPECT_EQ(f.cols(), 21);  // x from -0.5 to 1.55 -> floor(2.05/0.1) + 1
  EXPECT_EQ(f.rows(), 11);
  EXPECT_NEAR(f.Distance(0.05, 0.05), 0.0, 1e-6);
  EXPECT_NEAR(f.Distance(0.55, 0.05), 0.5, 1e-6);  // half way: 0.5 to either
  EXPECT_NEAR(f.Distance(0.05, 0.45), 0.4, 1e-6);
  EXPECT_NEAR(f.Distance(0.35, 0.45), 0.5, 1e-6);                    // 3-4-5 triangle
  EXPECT_NEAR(f.Distance(0.85, -0.35), std::hypot(0.2, 0.4), 1e-6);  // nearer the second point
  EXPECT_NEAR(f.Distance(0.51, 0.09), 0.5, 1e-6);                    // any point of the same cell
  EXPECT_TRUE(std::isinf(f.Distance(5.0, 5.0)));
}

TEST(LikelihoodFieldTest, LogLikelihoodIsTheGaussianPlusTheUniformFloor) {
  const LikelihoodField f = TwoPoints();
  EXPECT_NEAR(f.LogLikelihood(0.05, 0.05), std::log(1.0 + 0.05), 1e-6);
  // d = 0.4, sigma 0.2: exp(-0.16 / 0.08) = exp(-2).
  EXPECT_NEAR(f.LogLikelihood(0.05, 0.45), std::log(std::exp(-2.0) + 0.05), 1e-6);
  EXPECT_NEAR(f.LogLikelihood(-3.0, 0.0), std::log(0.05), 1e-12);  // outside the grid
}

TEST(LikelihoodFieldTest, RejectsBadOptionsAndAnEmptyMap) {
  LikelihoodFieldOptions o;
  o.sigma_hit = 0.0;
  try {
    LikelihoodField f({{0, 0}}, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_hit"), std::string::npos) << e.what();
  }
  o = {};
  o.resolution = -1;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_THROW(LikelihoodField({}, LikelihoodFieldOptions{}), InputError);
}

}  // namespace
}  // namespace ceilsim::relocalization
