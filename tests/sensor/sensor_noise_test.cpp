// Noise statistics against the model's own formulas, on a flat wall at a known depth.
#include "ceilsim/sensor/sensor_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/random.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"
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

double Phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }  // standard normal CDF

TEST(SensorNoise, GaussianDrawsAreStandardNormal) {
  // One million Ziggurat draws against N(0, 1): moments, the CDF at nine points, the mass
  // beyond the Ziggurat's tail boundary R = 3.4426 (drawn by its own path), and the
  // Kolmogorov-Smirnov distance. Tolerances are 5 standard errors of each statistic.
  SensorNoise n;
  n.seed = 123;
  const NoiseStream g(n, 7, NoiseStage::kAxial);
  const int count = 1000000;
  std::vector<double> x(count);
  double s1 = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < count; ++i) {
    x[size_t(i)] = g.Gaussian(uint64_t(i));
    s1 += x[size_t(i)], s2 += x[size_t(i)] * x[size_t(i)], s4 += std::pow(x[size_t(i)], 4);
  }
  const double N = count;
  EXPECT_NEAR(s1 / N, 0.0, 5.0 / std::sqrt(N));         // sd of the mean: 1 / sqrt(N)
  EXPECT_NEAR(s2 / N, 1.0, 5.0 * std::sqrt(2.0 / N));   // Var(x^2) = 3 - 1 = 2
  EXPECT_NEAR(s4 / N, 3.0, 5.0 * std::sqrt(96.0 / N));  // Var(x^4) = 105 - 9 = 96
  std::sort(x.begin(), x.end());
  for (double z : {-3.0, -2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0, 3.0}) {
    const double p = Phi(z);
    const double below = double(std::lower_bound(x.begin(), x.end(), z) - x.begin()) / N;
    EXPECT_NEAR(below, p, 5.0 * std::sqrt(p * (1 - p) / N)) << "z = " << z;
  }
  const double R = 3.442619855899, tail = 2.0 * (1.0 - Phi(R));  // 5.76e-4
  const double beyond = double((std::lower_bound(x.begin(), x.end(), -R) - x.begin()) +
                               (x.end() - std::upper_bound(x.begin(), x.end(), R))) /
                        N;
  EXPECT_NEAR(beyond, tail, 5.0 * std::sqrt(tail / N));
  EXPECT_GT(x.back(), 4.0);  // the tail path really ran: P(max of 1e6 > 4) = 1 - (1-3.2e-5)^1e6
  double ks = 0;
  for (int i = 0; i < count; i += 7) {  // every 7th order statistic
    const double p = Phi(x[size_t(i)]);
    ks = std::max({ks, std::abs(p - i / N), std::abs(p - (i + 1) / N)});
  }
  EXPECT_LT(ks, 1.95 / std::sqrt(N));  // the KS test's 0.1 % critical value
}

TEST(SensorNoise, StreamsArePureFunctionsOfSeedFrameStageIndex) {
  SensorNoise a, b;
  a.seed = 3, b.seed = 4;
  const NoiseStream s(a, 9, NoiseStage::kDropout);
  // The uniform draws are core/random.h's counter hash, bit for bit (dropout and edges kept
  // their bytes when the Gaussian changed).
  for (uint64_t i : {0ull, 1ull, 76799ull, 1ull << 40}) {
    EXPECT_EQ(s.Uniform(i), Uniform01(3, Mix64(9) ^ uint64_t(NoiseStage::kDropout), i));
    EXPECT_EQ(NoiseUniform(a, 9, NoiseStage::kDropout, i), s.Uniform(i));
  }
  const NoiseStream g(a, 9, NoiseStage::kAxial);
  EXPECT_EQ(g.Gaussian(5), NoiseGaussian(a, 9, NoiseStage::kAxial, 5));
  EXPECT_EQ(g.Gaussian(5), NoiseStream(a, 9, NoiseStage::kAxial).Gaussian(5));
  EXPECT_NE(g.Gaussian(5), NoiseStream(b, 9, NoiseStage::kAxial).Gaussian(5));
  EXPECT_NE(g.Gaussian(5), NoiseStream(a, 10, NoiseStage::kAxial).Gaussian(5));
  EXPECT_NE(g.Gaussian(5), NoiseStream(a, 9, NoiseStage::kLateralU).Gaussian(5));
  EXPECT_NE(g.Gaussian(5), g.Gaussian(6));
}

TEST(SensorNoise, AxialSigmaAtThreeDepths) {
  // The east wall at depth 1.0, 2.475 and 4.0 m: the depth error's sd against
  // sigma(z) = a + b (z - c)^2 = 1.884, 9.38 and 25.82 mm; 25 600 pixels each, the sd of a
  // sample sd is sigma / sqrt(2 n) = 0.44 %: tolerance 2.5 % (5.6 of them).
  SensorNoise n;
  n.seed = 8;
  n.axial = true;
  const World w = test::Box();
  const CameraOptions o = WallView(n);
  for (double z0 : {1.0, 2.475, 4.0}) {
    Pose p;
    p.position = {4.975 - z0, 2.5, 1.0};
    const ImageF depth = RangeToDepth(o.intrinsics, RenderRange(w, p, o, 3));
    double sum = 0, sum2 = 0;
    int count = 0;
    for (int row = 80; row < 160; ++row)
      for (int u = 0; u < 320; ++u) {
        const double e = depth.at(u, row) - z0;
        sum += e, sum2 += e * e, ++count;
      }
    const double mean = sum / count, sigma = std::sqrt(sum2 / count - mean * mean);
    const double expected = n.axial_a + n.axial_b * (z0 - n.axial_c) * (z0 - n.axial_c);
    EXPECT_NEAR(sigma, expected, 0.025 * expected) << "depth " << z0;
    EXPECT_NEAR(mean, 0.0, 5.0 * expected / std::sqrt(count)) << "depth " << z0;
  }
}

TEST(SensorNoise, LateralSigmaAtAnEdge) {
  // The pillar's face x = 3.0 at depth 0.5 m spans y in [2.4, 2.6): from (2.5, 2.5) the ray
  // through image column coordinate uc (pixel u's centre is u + 0.5) hits it when
  // |W/2 - uc| < 0.2 f, f = 160 / tan(30 deg) = 277.128, i.e. uc in (104.574, 215.426). With
  // the ray moved by sigma g, g ~ N(0, 1), pixel u sees the pillar with probability
  // Phi((u + 0.5 - 104.574) / sigma) near the left edge and Phi((215.426 - u - 0.5) / sigma)
  // near the right one. 240 pixels a column: tolerance 5 binomial sd (+ 1/240).
  for (double sigma : {0.8, 2.0}) {
    SensorNoise n;
    n.seed = 21;
    n.lateral = true;
    n.lateral_sigma_px = sigma;
    const World w = test::BoxWithPillar();
    const ImageF r = RenderRange(w, FacingEastWall(), WallView(n), 1);
    const double f = 160.0 / std::tan(Deg2Rad(30.0)), lo = 160.0 - 0.2 * f, hi = 160.0 + 0.2 * f;
    for (int u = 96; u < 224; ++u) {
      if (u > 112 && u < 208) continue;
      int pillar = 0;
      for (int row = 0; row < 240; ++row) pillar += r.at(u, row) < 1.0f;
      const double uc = u + 0.5;
      const double p = uc < 160.0 ? Phi((uc - lo) / sigma) : Phi((hi - uc) / sigma);
      EXPECT_NEAR(pillar / 240.0, p, 5.0 * std::sqrt(p * (1 - p) / 240.0) + 1.0 / 240.0)
          << "sigma " << sigma << " column " << u;
    }
  }
}

TEST(SensorNoise, KinectSameBytesForOneToFourThreads) {
  // The whole Kinect chain on the default apartment, a level and a tilted pose, both casters.
  const World w = LoadWorldOrDefault("default");
  Pose level, tilted;
  level.position = tilted.position = {2.0, 2.0, 0.6};
  level.yaw = 0.3;
  tilted.yaw = -2.0, tilted.pitch = Deg2Rad(25.0), tilted.roll = Deg2Rad(-8.0);
  for (CastMethod m : {CastMethod::kExact, CastMethod::kMarch}) {
    CameraOptions o = WallView(SensorNoise::Kinect(99));
    o.intrinsics.min_range = 0.1;
    o.method = m;
    if (m == CastMethod::kMarch) o.intrinsics.width = 80, o.intrinsics.height = 60;
    for (const Pose& p : {level, tilted}) {
      o.threads = 1;
      const ImageF one = RenderRange(w, p, o, 12);
      int valid = 0;
      for (float v : one.data) valid += v > 0.0f;
      EXPECT_GT(valid, int(one.data.size()) / 2);
      for (int threads : {2, 3, 4}) {
        o.threads = threads;
        const ImageF other = RenderRange(w, p, o, 12);
        ASSERT_EQ(other.data.size(), one.data.size());
        EXPECT_EQ(0,
                  std::memcmp(one.data.data(), other.data.data(), one.data.size() * sizeof(float)))
            << ToString(m) << " threads " << threads;
      }
    }
  }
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

// The quantisation stage rounds 1/z to disparity steps without libm's round; the result is
// the formula's with std::round bit for bit: ranges from 1 cm (1/z beyond the 4096-entry
// table of 1/n) to 8 m, at every pixel of a 320 x 240 image (each its own axis cosine), and
// ranges near half steps, 1/z = (n + 1/2) c (up to the float image's rounding: an exact tie
// cannot be made through a float range; round's half-away-from-zero is kept for it anyway).
TEST(SensorNoise, QuantisationIsTheRoundedFormula) {
  SensorNoise n;
  n.quantize = true;
  CameraIntrinsics K;
  K.width = 320, K.height = 240, K.min_range = 0.0, K.max_range = 20.0;
  ImageF range(K.width, K.height, 0.0f);
  Rng rng(9);
  const double c = n.quant_coefficient, f = K.Focal();
  for (size_t i = 0; i < range.data.size(); ++i) {
    const int u = int(i % K.width), row = int(i / K.width);
    const double a = K.width / 2.0 - (u + 0.5), b = K.height / 2.0 - (row + 0.5);
    const double cos_axis = f / std::sqrt(f * f + a * a + b * b);
    double t = i % 3 == 0 ? 0.01 + 0.2 * rng.Uniform() : 0.2 + 7.8 * rng.Uniform();
    if (i % 5 == 0) t = 1.0 / ((double(1 + i % 4000) + 0.5) * c) / cos_axis;  // near half steps
    range.data[i] = float(t);
  }
  ImageF noisy = range;
  ApplyImageNoise(K, n, 0, &noisy, 2);
  long moved = 0;
  for (size_t i = 0; i < range.data.size(); ++i) {
    const int u = int(i % K.width), row = int(i / K.width);
    const double a = K.width / 2.0 - (u + 0.5), b = K.height / 2.0 - (row + 0.5);
    const double norm = std::sqrt(f * f + a * a + b * b);
    const double z = double(range.data[i]) * (f / norm);
    const double steps = std::round((1.0 / z) * (1.0 / c));
    double t = 0.0;
    if (steps > 0.0)
      t = (norm / f) * (1.0 / c) * (steps < 4096.0 ? 1.0 / double(size_t(steps)) : 1.0 / steps);
    const float expect = (t > 0.0 && t <= K.max_range) ? float(t) : 0.0f;
    ASSERT_EQ(noisy.data[i], expect) << i << " range " << range.data[i];
    moved += noisy.data[i] != range.data[i];
  }
  EXPECT_GT(moved, long(range.data.size()) * 9 / 10);
}

TEST(SensorNoise, KinectImageStagesAreThePerPixelFormulas) {
  // ApplyImageNoise with the Kinect chain (edges, dropout, axial, quantisation) on a 320x240
  // image of ranges 0.05..9 m with holes and depth steps, 1 and 2 threads, against the
  // stages written out pixel by pixel with the same draws: every pixel bit for bit.
  const SensorNoise n = SensorNoise::Kinect(4);
  CameraIntrinsics K;
  K.width = 320, K.height = 240, K.min_range = 0.1, K.max_range = 8.0;
  ImageF range(K.width, K.height, 0.0f);
  Rng rng(21);
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) {
      const double base = 0.05 + 0.9 * double((u / 23 + row / 17) % 10);  // steps: edges
      range.at(u, row) = rng.Uniform() < 0.05 ? 0.0f : float(base + 0.05 * rng.Uniform());
    }
  const uint64_t frame = 17;
  const NoiseStream missing(n, frame, NoiseStage::kEdgeMissing),
      blend(n, frame, NoiseStage::kEdgeBlend);
  const NoiseStream axial(n, frame, NoiseStage::kAxial), dropout(n, frame, NoiseStage::kDropout);
  const double f = K.Focal(), c = n.quant_coefficient;
  const float threshold = float(n.edge_threshold);
  ImageF want = range;
  long flying = 0, dropped = 0, quantised = 0;
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) {
      const size_t i = size_t(row) * size_t(K.width) + size_t(u);
      float value = range.data[i];
      if (!(value > 0.0f)) continue;
      float near = value;
      for (const auto& [du, dr] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        if (u + du < 0 || u + du >= K.width || row + dr < 0 || row + dr >= K.height) continue;
        const float q = range.at(u + du, row + dr);
        if (q > 0.0f && value - q > threshold) near = std::min(near, q);
      }
      if (near != value) {
        if (missing.Uniform(i) < n.edge_missing_probability) {
          want.data[i] = 0.0f;
          continue;
        }
        value = float(near + blend.Uniform(i) * (value - near));
        ++flying;
      }
      if (dropout.Uniform(i) < n.dropout_probability) {
        want.data[i] = 0.0f;
        ++dropped;
        continue;
      }
      const double a = K.width / 2.0 - (u + 0.5), b = K.height / 2.0 - (row + 0.5);
      const double norm = std::sqrt(f * f + a * a + b * b);
      double z = double(value) * (f / norm);
      const double dz = z - n.axial_c;
      z += (n.axial_a + n.axial_b * dz * dz) * axial.Gaussian(i);
      double t = 0.0;
      if (z > 0.0) {
        const double steps = std::round((1.0 / z) * (1.0 / c));
        if (steps > 0.0)
          t = (norm / f) * (1.0 / c) * (steps < 4096.0 ? 1.0 / double(size_t(steps)) : 1.0 / steps);
      }
      want.data[i] = (t > 0.0 && t >= K.min_range && t <= K.max_range) ? float(t) : 0.0f;
      quantised += want.data[i] > 0.0f;
    }
  EXPECT_GT(flying, 500);
  EXPECT_GT(dropped, 400);
  EXPECT_GT(quantised, 50000);
  for (int threads : {1, 2}) {
    ImageF got = range;
    ApplyImageNoise(K, n, frame, &got, threads);
    for (size_t i = 0; i < got.data.size(); ++i)
      ASSERT_EQ(got.data[i], want.data[i]) << "pixel " << i << ", " << threads << " threads";
  }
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
