// The camera: image orientation and pose signs (CONVENTIONS.md), DEPTH vs RANGE, the shared
// column fast path against the per-pixel path, jittered (lateral-noise) rays against casting
// each on its own, thread-count independence.
#include "ceilsim/sensor/range_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "ceilsim/core/error.h"
#include "ceilsim/core/random.h"
#include "ceilsim/sensor/exact_caster.h"
#include "ceilsim/world/world_loader.h"
#include "test_worlds.h"

namespace ceilsim {
namespace {

using Eigen::Vector3d;

CameraOptions Options(int w = 321, int h = 241) {
  CameraOptions o;
  o.intrinsics.width = w;
  o.intrinsics.height = h;
  o.intrinsics.hfov = Deg2Rad(60.0);
  o.intrinsics.min_range = 0.0;
  o.intrinsics.max_range = 20.0;
  o.threads = 2;
  return o;
}

Pose At(double x, double y, double z, double yaw_deg, double pitch_deg = 0, double roll_deg = 0) {
  Pose p;
  p.position = {x, y, z};
  p.yaw = Deg2Rad(yaw_deg), p.pitch = Deg2Rad(pitch_deg), p.roll = Deg2Rad(roll_deg);
  return p;
}

// 321 x 241: the centre pixel (160, 120) looks exactly along the optical axis.
float Centre(const ImageF& im) { return im.at(160, 120); }

TEST(RangeCamera, YawPitchRollSigns) {
  const World w = test::Box();
  const CameraOptions o = Options();
  EXPECT_NEAR(Centre(RenderRange(w, At(2.5, 1.0, 1.0, 0), o)), 2.475, 1e-6);    // east wall
  EXPECT_NEAR(Centre(RenderRange(w, At(2.5, 1.0, 1.0, 90), o)), 3.975, 1e-6);   // north wall
  EXPECT_NEAR(Centre(RenderRange(w, At(1.0, 2.5, 1.0, 180), o)), 0.975, 1e-6);  // west wall
  EXPECT_NEAR(Centre(RenderRange(w, At(2.5, 2.5, 1.0, 0, 45), o)), 1.5 * std::sqrt(2.0), 1e-6);   // up
  EXPECT_NEAR(Centre(RenderRange(w, At(2.5, 2.5, 1.0, 0, -45), o)), 1.0 * std::sqrt(2.0), 1e-6);  // down
  // Roll +90 lifts the left side: R = Rx(90) maps body (f, a, b) to world (f, -b, a), so the
  // left column (a > 0) looks up at the ceiling and the right column down at the floor.
  const ImageF rolled = RenderRange(w, At(0.5, 2.5, 1.0, 0, 0, 90), o);
  const CameraIntrinsics& K = o.intrinsics;
  const double f = K.Focal(), a = 160.0;  // column 0: a = W/2 - 0.5 = 160, row 120: b = 0
  const double n = std::hypot(f, a);
  EXPECT_NEAR(rolled.at(0, 120), 1.5 / (a / n), 1e-5);    // ceiling
  EXPECT_NEAR(rolled.at(320, 120), 1.0 / (a / n), 1e-5);  // floor
}

TEST(RangeCamera, ImageOrientation) {
  // Near the north wall, looking east: the wall on the camera's left (+y) fills the left
  // columns at short range; the bottom rows see the floor, the top rows the ceiling.
  const World w = test::Box();
  const CameraOptions o = Options();
  const ImageF im = RenderRange(w, At(1.0, 4.5, 1.0, 0), o);
  const CameraIntrinsics& K = o.intrinsics;
  const double f = K.Focal();
  // Column 0, row 120: body ray (f, 160, 0): reaches y = 4.975 at t = 0.475 * |ray| / 160.
  EXPECT_NEAR(im.at(0, 120), 0.475 * std::hypot(f, 160.0) / 160.0, 1e-5);
  EXPECT_GT(im.at(320, 120), 2.0f * im.at(0, 120));  // right side looks into the room
  // Bottom row, centre column: body ray (f, 0, -120): the floor at t = 1.0 * |ray| / 120.
  EXPECT_NEAR(im.at(160, 240), std::hypot(f, 120.0) / 120.0, 1e-5);
  EXPECT_NEAR(im.at(160, 0), 1.5 * std::hypot(f, 120.0) / 120.0, 1e-5);  // top: ceiling
}

TEST(RangeCamera, DepthIsRangeTimesCosine) {
  const World w = test::Box();
  const CameraOptions o = Options(320, 240);
  const ImageF range = RenderRange(w, At(2.5, 2.5, 1.0, 0), o);
  const ImageF depth = RangeToDepth(o.intrinsics, range);
  // Middle rows see the flat east wall: depth is its distance whatever the pixel.
  for (int row = 100; row < 140; ++row)
    for (int u = 0; u < 320; ++u) ASSERT_NEAR(depth.at(u, row), 2.475, 2e-6) << u << "," << row;
  // The range itself grows away from the centre as 1/cos.
  EXPECT_GT(range.at(0, 120), range.at(160, 120) + 0.2f);
}

TEST(RangeCamera, MinAndMaxRange) {
  const World w = test::Box();
  CameraOptions o = Options();
  o.intrinsics.max_range = 2.0;
  EXPECT_EQ(Centre(RenderRange(w, At(2.5, 2.5, 1.0, 0), o)), 0.0f);  // wall at 2.475 > 2.0
  o.intrinsics.max_range = 20.0;
  o.intrinsics.min_range = 3.0;
  EXPECT_EQ(Centre(RenderRange(w, At(2.5, 2.5, 1.0, 0), o)), 0.0f);  // nearer than min_range
}

World Cluttered() {
  World w = test::BoxWithPillar();
  test::SetWall(w, 30, 150, 90, 153);
  test::SetWall(w, 160, 40, 163, 43);
  test::SetFloor(w, 20, 20, 60, 60, 0.15f);
  test::SetFloor(w, 150, 20, 180, 180, -0.05f);
  VoxelObject ob;
  ob.nx = 8, ob.ny = 6, ob.nz = 12, ob.voxel = 0.05, ob.position = {1.5, 3.0, 0.0};
  for (int i = 0; i < 8 * 6 * 12; ++i) ob.filled.push_back(uint8_t((i * 7919) % 10 < 3));
  w.objects.push_back(ob);
  w.Finalize();
  return w;
}

TEST(RangeCamera, SharedColumnsEqualPerPixel) {
  const World w = Cluttered();
  const CameraOptions o = Options(160, 120);
  int compared = 0;
  for (const Pose& p : {At(2.5, 2.5, 1.0, 10), At(0.6, 0.7, 0.4, 37), At(4.2, 0.8, 0.1, 135),
                        At(1.0, 4.0, 2.2, -80), At(2.0, 3.5, 0.3, 200), At(3.5, 2.5, 1.2, 180)}) {
    ASSERT_TRUE(PixelRays(p, o.intrinsics).Level());
    const ImageF fast = RenderRangeExact(w, p, o), slow = RenderRangePerPixel(w, p, o);
    for (size_t i = 0; i < fast.data.size(); ++i) {
      ASSERT_NEAR(fast.data[i], slow.data[i], 1e-9) << FormatPose(p) << " pixel " << i;
      compared += fast.data[i] > 0;
    }
  }
  EXPECT_GT(compared, 6 * 160 * 120 * 9 / 10);
  EXPECT_FALSE(PixelRays(At(1, 1, 1, 0, 5), o.intrinsics).Level());
}

TEST(RangeCamera, BisectedColumnsEqualPerPixel) {
  // Tilted poses take the bisection path (shared faces between traced rows), including
  // looking straight down (the nadir inside the image) and a 90 degree roll.
  const World w = Cluttered();
  const CameraOptions o = Options(160, 120);
  for (const Pose& p : {At(2.5, 2.5, 1.0, 10, 20, 0), At(0.6, 0.7, 0.4, 37, -30, 8), At(4.2, 0.8, 0.3, 135, 5, -20),
                        At(1.0, 4.0, 2.2, -80, -90, 0), At(2.0, 3.5, 0.3, 200, 60, 90), At(1.7, 2.9, 1.0, 0, -50, 3)}) {
    ASSERT_FALSE(PixelRays(p, o.intrinsics).Level());
    const ImageF fast = RenderRangeExact(w, p, o), slow = RenderRangePerPixel(w, p, o);
    for (size_t i = 0; i < fast.data.size(); ++i)
      ASSERT_NEAR(fast.data[i], slow.data[i], 1e-9) << FormatPose(p) << " pixel " << i;
  }
}

// The lateral-noise reference: every jittered ray cast on its own with ExactCaster::Cast (what
// RenderRange did before the jittered rays shared wall faces).
ImageF JitteredPerPixel(const World& w, const Pose& p, const CameraOptions& o, uint64_t frame) {
  const CameraIntrinsics& K = o.intrinsics;
  const SensorNoise& n = o.noise;
  const PixelRays rays(p, K);
  const ExactCaster caster(w, /*accelerate_floor=*/true);
  ImageF out(K.width, K.height, 0.0f);
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) {
      const uint64_t i = uint64_t(row) * K.width + u;
      const double du = n.lateral_sigma_px * NoiseGaussian(n, frame, NoiseStage::kLateralU, i);
      const double dv = n.lateral_sigma_px * NoiseGaussian(n, frame, NoiseStage::kLateralV, i);
      const double t = caster.Cast(p.position, rays.Dir(u + du, row + dv), K.max_range);
      out.data[i] = (t <= K.max_range && t >= K.min_range && t > 0.0) ? float(t) : 0.0f;
    }
  if (n.edges || n.axial || n.quantize || n.dropout) ApplyImageNoise(K, n, frame, &out);
  return out;
}

TEST(RangeCamera, JitteredSharedFacesEqualPerPixel) {
  // Lateral noise: jittered rays share wall faces between traced key boundaries. Level and
  // tilted poses, looking straight down and up, a 90 degree roll, a 150 degree field of view,
  // a large sigma; byte for byte against casting every jittered ray, for 1 to 3 threads.
  const World w = Cluttered();
  CameraOptions o = Options(160, 120);
  o.noise.lateral = true;
  const Pose poses[] = {At(2.5, 2.5, 1.0, 10), At(0.6, 0.7, 0.4, 37), At(4.2, 0.8, 0.1, 135),
                        At(1.0, 4.0, 2.2, -80, -90, 0), At(2.0, 3.5, 0.3, 200, 60, 90),
                        At(1.7, 2.9, 1.0, 0, -50, 3), At(2.5, 2.5, 1.2, 180, 90, 0),
                        At(3.5, 2.5, 1.2, 180, 8, -4),
                        // the pit x in [3.75, 4.5) just beyond the camera's flat square
                        At(3.5, 1.0, 0.5, 0, -30, 0), At(3.6, 1.0, 0.5, 0)};
  int valid = 0;
  for (int variant = 0; variant < 4; ++variant) {
    o.noise.seed = 7 + variant;
    o.noise.lateral_sigma_px = variant == 2 ? 5.0 : 0.8;
    o.intrinsics.hfov = Deg2Rad(variant == 1 ? 150.0 : 60.0);
    if (variant == 3) o.noise = SensorNoise::Kinect(11);  // the other stages after it
    for (const Pose& p : poses) {
      const ImageF slow = JitteredPerPixel(w, p, o, 5);
      for (int threads : {1, 2, 3}) {
        o.threads = threads;
        const ImageF fast = RenderRange(w, p, o, 5);
        ASSERT_EQ(fast.data.size(), slow.data.size());
        for (size_t i = 0; i < fast.data.size(); ++i)
          ASSERT_EQ(fast.data[i], slow.data[i])
              << FormatPose(p) << " variant " << variant << " pixel " << i;
      }
      for (float v : slow.data) valid += v > 0.0f;
    }
  }
  EXPECT_GT(valid, 4 * 10 * 160 * 120 * 8 / 10);  // most pixels hit something
  // Starting inside a wall: nothing at all, as Cast gives.
  const ImageF inside = RenderRange(w, At(3.1, 2.5, 1.0, 0), o, 5);
  for (float v : inside.data) ASSERT_EQ(v, 0.0f);
}

// PixelRays::Dir writes out the operations of Eigen's `R * (v * inv_norm)` (which it was) so
// the column renderers can take the same numbers two rays at a time: the same bits, for whole
// and fractional (jittered) pixel positions and any rotation.
TEST(RangeCamera, PixelRaysAreEigensProduct) {
  Rng rng(5);
  long compared = 0;
  for (int k = 0; k < 40; ++k) {
    const Pose p =
        At(0, 0, 0, 360 * rng.Uniform() - 180, 180 * rng.Uniform() - 90, 360 * rng.Uniform() - 180);
    CameraIntrinsics K = Options(320 + k, 240 + k).intrinsics;
    K.hfov = Deg2Rad(20.0 + 3.0 * k);
    const PixelRays rays(p, K);
    const Eigen::Matrix3d R = p.Rotation();
    for (int i = 0; i < 2000; ++i) {
      const double u = i % 2 ? double(i % K.width) : K.width * rng.Uniform();
      const double row = i % 2 ? double(i % K.height) : K.height * rng.Uniform();
      const Vector3d v(K.Focal(), K.width / 2.0 - (u + 0.5), K.height / 2.0 - (row + 0.5));
      const double inv_norm = 1.0 / std::sqrt(v.squaredNorm());
      const Vector3d eigen = R * (v * inv_norm);
      double inv;
      const Vector3d d = rays.Dir(u, row, &inv);
      ASSERT_EQ(inv, inv_norm);
      ASSERT_EQ(d.x(), eigen.x()) << k << " " << i;
      ASSERT_EQ(d.y(), eigen.y()) << k << " " << i;
      ASSERT_EQ(d.z(), eigen.z()) << k << " " << i;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 80000);
}

// Tilted frames (faces by azimuth, a key bisection down each column, rows that need no wall,
// two rays at a time, the object window with boxes beside and behind the camera) against
// casting every pixel with ExactCaster::Cast: the same bytes, for 1 to 3 threads, odd and
// even image sizes, on the cluttered box and the default apartment; random poses with pitch
// +-30 and roll +-10 degrees (the benchmark's) and extreme ones.
TEST(RangeCamera, TiltedFramesAreThePerPixelBytes) {
  const World cluttered = Cluttered();
  const World apartment = LoadWorldOrDefault("default");
  Rng rng(17);
  long valid = 0, compared = 0;
  for (const World* w : {&cluttered, &apartment}) {
    std::vector<Pose> poses;
    if (w == &cluttered)  // beside, inside and behind the voxel object's box ([1.5, 1.9] x
                          // [3.0, 3.3] x [0, 0.6])
      for (const Pose& p : {At(1.45, 3.1, 0.3, 0, 10, 5), At(1.7, 2.9, 0.3, -90, 20, -8),
                            At(1.7, 3.4, 0.7, 90, -30, 3), At(2.0, 3.15, 0.2, 180, 5, 10),
                            At(1.72, 3.13, 0.31, 30, -12, 4), At(2.5, 2.5, 1.0, 0, -89, 0),
                            At(2.5, 1.0, 1.2, 45, 60, 90),
                            // close to a wall or the pillar, looking at it and down: floor hits
                            // just in front of the face, walls just beyond the free square
                            At(4.85, 2.0, 0.3, 0, -40, 5), At(4.9, 4.9, 0.25, 45, -30, -8),
                            At(2.9, 2.5, 0.2, 0, -35, 2), At(3.1, 2.33, 0.15, 90, -25, -6),
                            At(0.12, 1.0, 0.4, 180, -50, 9)})
        poses.push_back(p);
    while (poses.size() < 19) {
      const Eigen::Vector2d e = w->Extent();
      Pose p = At(w->origin.x() + e.x() * rng.Uniform(), w->origin.y() + e.y() * rng.Uniform(), 0,
                  360 * rng.Uniform() - 180, 60 * rng.Uniform() - 30, 20 * rng.Uniform() - 10);
      const Eigen::Vector2i c = w->CellOf(p.position.x(), p.position.y());
      if (w->IsWall(c.x(), c.y())) continue;
      p.position.z() = w->FloorAt(c.x(), c.y()) + 0.05 + 2.0 * rng.Uniform();
      poses.push_back(p);
    }
    for (size_t k = 0; k < poses.size(); ++k) {
      CameraOptions o = Options(k % 2 ? 97 : 120, k % 2 ? 73 : 90);
      if (PixelRays(poses[k], o.intrinsics).Level()) continue;
      const ImageF slow = RenderRangePerPixel(*w, poses[k], o);
      for (int threads : {1, 2, 3}) {
        o.threads = threads;
        const ImageF fast = RenderRangeExact(*w, poses[k], o);
        ASSERT_EQ(fast.data.size(), slow.data.size());
        for (size_t i = 0; i < fast.data.size(); ++i)
          ASSERT_EQ(fast.data[i], slow.data[i])
              << FormatPose(poses[k]) << " threads " << threads << " pixel " << i;
      }
      for (float v : slow.data) valid += v > 0.0f;
      compared += long(slow.data.size());
    }
  }
  EXPECT_GT(valid, compared * 8 / 10);
  EXPECT_GT(compared, 20 * 97 * 73);
}

TEST(RangeCamera, SameBytesForAnyThreadCount) {
  const World w = Cluttered();
  for (CastMethod m : {CastMethod::kExact, CastMethod::kMarch}) {
    CameraOptions o = Options(96, 72);
    o.method = m;
    o.noise = SensorNoise::Kinect(42);
    o.threads = 1;
    const ImageF a = RenderRange(w, At(1.0, 1.0, 1.0, 30, -10, 5), o, 3);
    o.threads = 2;
    const ImageF b = RenderRange(w, At(1.0, 1.0, 1.0, 30, -10, 5), o, 3);
    o.threads = 3;
    const ImageF c = RenderRange(w, At(1.0, 1.0, 1.0, 30, -10, 5), o, 3);
    ASSERT_EQ(a.data.size(), b.data.size());
    EXPECT_EQ(0, std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(a.data.data(), c.data.data(), a.data.size() * sizeof(float)));
    const ImageF other_frame = RenderRange(w, At(1.0, 1.0, 1.0, 30, -10, 5), o, 4);
    EXPECT_NE(0, std::memcmp(a.data.data(), other_frame.data.data(), a.data.size() * sizeof(float)));
  }
}

TEST(RangeCamera, OptionsValidate) {
  CameraOptions o = Options();
  EXPECT_NO_THROW(o.Validate("test"));
  o.march_step = 0.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = Options();
  o.threads = -1;
  EXPECT_THROW(o.Validate("test"), InputError);
  EXPECT_EQ(ParseCastMethod("march", "--method"), CastMethod::kMarch);
  EXPECT_THROW(ParseCastMethod("fast", "--method"), InputError);
}

}  // namespace
}  // namespace ceilsim
