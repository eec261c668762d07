// Noise statistics against the model's own formulas, on a flat wall at a known depth.
#include "ceilsim/sensor/sensor_noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/sensor/range_camera.h"
#include "test_worlds.h"

namespace ceilsim {
namespace {

CameraOptions WallView(const SensorNoise& noise) {
  CameraOptions o;
  o.intrinsics.width = 320;
  o.intrinsics.height = 240;
  o.intrinsics.min_range = 0.0;
  o.threads = 2;
  o.noise = noise;
  return o;
}

Pose FacingEastWall() {  // the east wall face x = 4.975 at depth 2.475
  Pose p;
  p.position = {2.5, 2.5, 1.0};
  return p;
}

TEST(SensorNoise, OffByDefaultAndValidated) {
  SensorNoise n;
  EXPECT_FALSE(n.AnyOn());
  EXPECT_NO_THROW(n.Validate("n"));
  EXPECT_TRUE(SensorNoise::Kinect(1).AnyOn());
  SensorNoise bad = n;
  bad.axial_a = -0.1;
  EXPECT_THROW(bad.Validate("n"), InputError);
  bad = n, bad.dropout_probability = 1.5;
  EXPECT_THROW(bad.Validate("n"), InputError);
  bad = n, bad.edge_missing_probability = -0.01;
  EXPECT_THROW(bad.Validate("n"), InputError);
  bad = n, bad.lateral_sigma_px = -1;
  EXPECT_THROW(bad.Validate("n"), InputError);
  bad = n, bad.quant_coefficient = 0, bad.quant_step = 0;
  EXPECT_THROW(bad.Validate("n"), InputError);
}

TEST(SensorNoise, AxialSigmaMatchesModel) {
  SensorNoise n;
  n.seed = 5;
  n.axial = true;
  const World w = test::Box();
  const CameraOptions o = WallView(n);
  const ImageF depth = RangeToDepth(o.intrinsics, RenderRange(w, FacingEastWall(), o));
  double sum = 0, sum2 = 0;
  int count = 0;
  for (int row = 80; row < 160; ++row)  // the wall rows
    for (int u = 0; u < 320; ++u) {
      const double e = depth.at(u, row) - 2.475;
      sum += e, sum2 += e * e, ++count;
    }
  const double mean = sum / count, sigma = std::sqrt(sum2 / count - mean * mean);
  const double expected = n.axial_a + n.axial_b * (2.475 - n.axial_c) * (2.475 - n.axial_c);  // 0.00938 m
  EXPECT_NEAR(sigma, expected, 0.03 * expected);
  EXPECT_NEAR(mean, 0.0, 4.0 * expected / std::sqrt(count));
}

TEST(SensorNoise, DropoutRate) {
  SensorNoise n;
  n.dropout = true;
  n.dropout_probability = 0.2;
  const World w = test::Box();
  const ImageF r = RenderRange(w, FacingEastWall(), WallView(n));
  int zero = 0;
  for (float v : r.data) zero += v == 0.0f;
  // 76800 pixels, all valid before dropout: binomial sd = sqrt(n p (1-p)) = 111.
  EXPECT_NEAR(zero, 0.2 * 76800, 4 * 111);
}

TEST(SensorNoise, QuantisationOnDisparitySteps) {
  SensorNoise n;
  n.quantize = true;
  const World w = test::Box();
  const CameraOptions o = WallView(n);
  const ImageF depth = RangeToDepth(o.intrinsics, RenderRange(w, FacingEastWall(), o));
  // 1/z on multiples of c; at 2.475 m the nearest step is 1/(c * round(1/(2.475 c))).
  const double c = n.quant_coefficient, z = 1.0 / (c * std::round(1.0 / (2.475 * c)));
  for (int u = 0; u < 320; ++u) ASSERT_NEAR(depth.at(u, 120), z, 1e-5);
  EXPECT_GT(std::abs(z - 2.475), 1e-4);  // it really moved: the step is c z^2 = 17 mm here
}

TEST(SensorNoise, EdgesMissingOrFlying) {
  SensorNoise n;
  n.edges = true;
  n.edge_missing_probability = 0.5;
  const World w = test::BoxWithPillar();  // pillar face at 0.5 m, wall behind at 2.475 m
  CameraOptions clean = WallView(SensorNoise{});
  const ImageF a = RenderRange(w, FacingEastWall(), clean);
  const ImageF b = RenderRange(w, FacingEastWall(), WallView(n));
  int missing = 0, flying = 0, changed_near = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    if (a.data[i] == b.data[i]) continue;
    if (a.data[i] < 1.0f) ++changed_near;  // the near side never changes
    if (b.data[i] == 0.0f) ++missing;
    else if (b.data[i] > 0.5f && b.data[i] < a.data[i]) ++flying;
  }
  EXPECT_EQ(changed_near, 0);
  EXPECT_GT(missing, 50);
  EXPECT_GT(flying, 50);
  EXPECT_NEAR(double(missing) / (missing + flying), 0.5, 0.15);
}

TEST(SensorNoise, LateralMovesEdgesOnly) {
  SensorNoise n;
  n.lateral = true;
  const World w = test::Box();
  const ImageF a = RenderRange(w, FacingEastWall(), WallView(SensorNoise{}));
  const ImageF b = RenderRange(w, FacingEastWall(), WallView(n));
  // On the flat wall, a displaced ray still measures the wall: depth stays 2.475.
  const CameraIntrinsics K = WallView(n).intrinsics;
  const ImageF db = RangeToDepth(K, b);
  // Near the axis the pixel-centre cosine barely differs from the displaced ray's.
  for (int row = 110; row < 130; ++row)
    for (int u = 150; u < 170; ++u) ASSERT_NEAR(db.at(u, row), 2.475, 2e-3);
  int differ = 0;
  for (size_t i = 0; i < a.data.size(); ++i) differ += a.data[i] != b.data[i];
  EXPECT_GT(differ, 1000);  // ranges (not depths) do move with the ray
}

}  // namespace
}  // namespace ceilsim
