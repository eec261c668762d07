#include "ceilsim/relocalization/density_field.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/relocalization/scan_beams.h"

namespace ceilsim::relocalization {
namespace {

TEST(DensityFieldTest, OnePointIsAGaussianAroundIt) {
  // A point at a cell centre of the 0.025 m grid: density exp(-d^2 / 2 sigma^2) of the peak.
  DensityFieldOptions o;
  o.sigma = 0.05;
  o.floor = 0.01;
  const DensityField f({{1.0125, 1.0125}}, o);
  EXPECT_NEAR(f.LogDensity(1.0125, 1.0125), std::log(1.0 + 0.01), 1e-6);
  // One sigma away along x, on cell centres (no interpolation): exp(-0.5).
  EXPECT_NEAR(f.LogDensity(1.0625, 1.0125), std::log(std::exp(-0.5) + 0.01), 1e-6);
  EXPECT_NEAR(f.LogDensity(1.0125, 0.9625), std::log(std::exp(-0.5) + 0.01), 1e-6);
  EXPECT_NEAR(f.LogDensity(5.0, 5.0), std::log(0.01), 1e-12);  // outside the grid
}

TEST(DensityFieldTest, PeaksWhereAThickWallIsDensest) {
  // A wall 0.2 m thick (x in [2.0, 2.2]) whose points crowd at x = 2.05: the density's
  // maximum along x is there, while every x in the wall is at distance 0 from a point.
  std::vector<Eigen::Vector2d> pts;
  for (double y = 0.0; y <= 1.0; y += 0.02) {
    for (double x = 2.0; x <= 2.2 + 1e-9; x += 0.05) pts.emplace_back(x, y);
    for (int k = 0; k < 4; ++k) pts.emplace_back(2.05, y);
  }
  const DensityField f(pts, DensityFieldOptions{});
  double best_x = 0, best = -1e9;
  for (double x = 1.9; x <= 2.3; x += 0.005)
    if (f.LogDensity(x, 0.5) > best) best = f.LogDensity(x, 0.5), best_x = x;
  EXPECT_NEAR(best_x, 2.05, 0.015);
}

TEST(DensityFieldTest, BadOptionsNameTheField) {
  DensityFieldOptions o;
  o.sigma = 0;
  try {
    o.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("relocalization.density.sigma"), std::string::npos);
  }
  EXPECT_THROW(DensityField({}, DensityFieldOptions{}), InputError);
}

TEST(SpreadOverBearingTest, KeepsEvenlySpacedBearings) {
  // 12 points every 30 deg on a unit circle, 4 kept: one every 90 deg.
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k < 12; ++k) pts.emplace_back(std::cos(k * M_PI / 6), std::sin(k * M_PI / 6));
  const std::vector<Eigen::Vector2d> kept = SpreadOverBearing(pts, 4);
  ASSERT_EQ(kept.size(), 4u);
  for (size_t i = 1; i < kept.size(); ++i) {
    const double a = std::atan2(kept[i].y(), kept[i].x()),
                 b = std::atan2(kept[i - 1].y(), kept[i - 1].x());
    EXPECT_NEAR(a - b, M_PI / 2, 1e-9);
  }
  EXPECT_EQ(SpreadOverBearing(pts, 20).size(), 12u);
}

}  // namespace
}  // namespace ceilsim::relocalization
