// The fused map (map.method: fused) on small worlds worked out by hand: a camera at the
// origin looking along +x at planes x = d, ranges given per pixel.
#include "ceilsim/mapping/surfel_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "ceilsim/core/random.h"
#include "ceilsim/mapping/point_map.h"
#include "synthetic_room.h"

namespace ceilsim {
namespace {

using Eigen::Vector3d;

CameraIntrinsics SmallCamera() {
  CameraIntrinsics K;
  K.width = 32;
  K.height = 24;
  K.hfov = 20.0 * 3.14159265358979323846 / 180.0;
  K.min_range = 0.1;
  K.max_range = 10.0;
  return K;
}

// A belief of a constant range sigma along the ray.
PointMapOptions FusedOptions(double sigma) {
  PointMapOptions o;
  o.method = MapMethod::kFused;
  o.fused.sensor = SensorBelief{sigma, 0.0, 0.0, 0.0, 0.0, 0.0};
  o.fused.sensor_from_camera = false;
  o.fused.surfel_size = 0.02;  // the figures below are worked out for 2 cm surfels
  return o;
}

// Body points of a frame whose pixel (u, v) sees range range(u, v) (0 = nothing), plus
// Gaussian noise of `sigma` along the ray, drawn from (seed, frame).
std::vector<Vector3d> Frame(const CameraIntrinsics& K, const std::function<double(int, int)>& range,
                            double sigma, uint64_t seed, uint64_t frame) {
  std::vector<Vector3d> pts;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const double r = range(u, v);
      if (!(r > 0)) continue;
      const uint64_t index = uint64_t(v * K.width + u);
      pts.push_back((r + sigma * Gaussian(seed, frame, index)) * K.UnitRay(u, v));
    }
  return pts;
}

// Range of the plane x = d along pixel (u, v)'s ray.
std::function<double(int, int)> Plane(const CameraIntrinsics& K, double d) {
  return [K, d](int u, int v) { return d / K.UnitRay(u, v).x(); };
}

struct PlaneError {
  double rms = 0.0;         // RMS of (x - d) over the confirmed surfels
  double rms_scaled = 0.0;  // RMS of (x - d) / sigma_normal(surfel), sigma from its weights
  size_t surfels = 0;
};
PlaneError ErrorOnPlane(const SurfelMap& map, double d) {
  PlaneError e;
  double s2 = 0.0, z2 = 0.0;
  for (const SurfelValue& s : map.Surfels()) {
    const double err = s.position.x() - d;
    s2 += err * err;
    z2 += (err / s.sigma) * (err / s.sigma);
    ++e.surfels;
  }
  if (e.surfels > 0) {
    e.rms = std::sqrt(s2 / double(e.surfels));
    e.rms_scaled = std::sqrt(z2 / double(e.surfels));
  }
  return e;
}

TEST(SurfelMap, SurfelIsSixteenBytes) { EXPECT_EQ(SurfelMap::kSurfelBytes, 16u); }

// Pooled over `trials` seeds: the plane x = d seen n times from the origin with range noise
// sigma along the rays.
PlaneError PooledPlaneError(const PointMapOptions& o, double d, double sigma, int n, int trials) {
  const CameraIntrinsics K = SmallCamera();
  PlaneError sum;
  double rms2 = 0.0, scaled2 = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    SurfelMap map(o);
    for (int f = 0; f < n; ++f)
      map.InsertFrame(Frame(K, Plane(K, d), sigma, 100 + uint64_t(trial), uint64_t(f)),
                      Eigen::Isometry3d::Identity(), K);
    const PlaneError e = ErrorOnPlane(map, d);
    rms2 += e.rms * e.rms * double(e.surfels);
    scaled2 += e.rms_scaled * e.rms_scaled * double(e.surfels);
    sum.surfels += e.surfels;
  }
  sum.rms = std::sqrt(rms2 / double(sum.surfels));
  sum.rms_scaled = std::sqrt(scaled2 / double(sum.surfels));
  return sum;
}

// A plane at 4 m seen N times from the same pose with range noise sigma = 1 cm. There a
// pixel's footprint (4.4 cm) exceeds a surfel's diameter (4 cm), so each surfel sees one
// pixel, the same every frame: its position is the mean of N measurements on one ray, whose
// error along the normal (x) is sigma * ray.x / sqrt(N). The gate is 5 sigma so that no
// measurement (p < 1e-6) falls outside it and starts a second surfel.
TEST(SurfelMap, PlaneErrorShrinksAsSigmaOverSqrtN) {
  const CameraIntrinsics K = SmallCamera();
  const double d = 4.0, sigma = 0.01;
  PointMapOptions o = FusedOptions(sigma);
  o.fused.gate_sigmas = 5.0;
  // RMS of ray.x over the pixels, all of which get a normal (at the image border from the
  // pixel and the pixel 2 strides inside).
  double rx2 = 0.0;
  int pixels = 0;
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      rx2 += K.UnitRay(u, v).x() * K.UnitRay(u, v).x();
      ++pixels;
    }
  const double ray_x = std::sqrt(rx2 / pixels);
  for (const int n : {2, 8, 32}) {
    const PlaneError e = PooledPlaneError(o, d, sigma, n, 6);
    EXPECT_EQ(e.surfels, size_t(6 * pixels)) << n;  // one surfel a pixel
    // 6 x 768 surfels: the RMS is known to 1.2 % (1 / sqrt(2 * 4608)); 5 % tolerance.
    EXPECT_NEAR(e.rms / (sigma * ray_x / std::sqrt(double(n))), 1.0, 0.05) << n;
    EXPECT_NEAR(e.rms_scaled, 1.0, 0.05) << n;  // the stored sigma is the error's sigma
  }
}

// The same at 2 m, where a surfel overlaps ~2 x 2 pixels and neighbours share them: the error
// still falls with N, and each surfel's stored sigma still describes its error.
TEST(SurfelMap, OverlappingSurfelsKeepTheirSigma) {
  const double d = 2.0, sigma = 0.01;
  const PointMapOptions o = FusedOptions(sigma);
  const PlaneError e4 = PooledPlaneError(o, d, sigma, 4, 6);
  const PlaneError e16 = PooledPlaneError(o, d, sigma, 16, 6);
  EXPECT_NEAR(e4.rms_scaled, 1.0, 0.15);
  EXPECT_NEAR(e16.rms_scaled, 1.0, 0.15);
  EXPECT_LT(e4.rms, sigma / std::sqrt(4.0) * 1.1);
  EXPECT_NEAR(e16.rms / e4.rms, 0.5, 0.1);
}

// A flying pixel: a column between a near wall (2 m, left half) and a far wall (4 m, right
// half) at 3 m, as a Kinect blends the two surfaces. No surfel may stay between the walls.
TEST(SurfelMap, FlyingPixelBetweenTwoWallsIsNotKept) {
  const CameraIntrinsics K = SmallCamera();
  PointMapOptions o = FusedOptions(0.002);
  SurfelMap map(o);
  const int edge = K.width / 2;
  auto scene = [&](int u, int v) {
    const double x = u < edge ? 2.0 : (u == edge ? 3.0 : 4.0);
    return x / K.UnitRay(u, v).x();
  };
  for (int f = 0; f < 30; ++f)
    map.InsertFrame(Frame(K, scene, 0.002, 7, uint64_t(f)), Eigen::Isometry3d::Identity(), K);
  size_t near = 0, far = 0;
  for (const SurfelValue& s : map.Surfels(true)) {
    EXPECT_FALSE(s.position.x() > 2.1 && s.position.x() < 3.9) << s.position.transpose();
    near += s.position.x() < 2.1;
    far += s.position.x() > 3.9;
  }
  EXPECT_GT(near, 20u);
  EXPECT_GT(far, 20u);
}

// Without keep_novel, a plane seen in a single frame only is never confirmed and has gone
// after timeout_frames.
TEST(SurfelMap, OnceSeenSurfelDisappearsAfterTheTimeout) {
  const CameraIntrinsics K = SmallCamera();
  PointMapOptions o = FusedOptions(0.002);
  o.fused.timeout_frames = 5;
  o.fused.keep_novel = false;
  SurfelMap map(o);
  map.InsertFrame(Frame(K, Plane(K, 2.0), 0.002, 3, 0), Eigen::Isometry3d::Identity(), K);
  const size_t created = map.NumSurfels();
  EXPECT_GT(created, 50u);
  EXPECT_EQ(map.NumConfirmed(), 0u);  // seen once: not part of the map yet
  for (int f = 1; f < 5; ++f) {
    map.InsertFrame({}, Eigen::Isometry3d::Identity(), K);
    EXPECT_EQ(map.NumSurfels(), created) << "frame " << f;
  }
  map.InsertFrame({}, Eigen::Isometry3d::Identity(), K);  // frame 5 = created + timeout
  EXPECT_EQ(map.NumSurfels(), 0u);

  // Seen twice, the plane is confirmed and stays.
  SurfelMap twice(o);
  for (int f = 0; f < 2; ++f)
    twice.InsertFrame(Frame(K, Plane(K, 2.0), 0.002, 3, uint64_t(f)), Eigen::Isometry3d::Identity(),
                      K);
  const size_t confirmed = twice.NumConfirmed();
  EXPECT_GT(confirmed, 50u);
  for (int f = 0; f < 20; ++f) twice.InsertFrame({}, Eigen::Isometry3d::Identity(), K);
  EXPECT_EQ(twice.NumConfirmed(), confirmed);
}

// A confirmed wall at 2 m that has gone (an opened door): the wall at 4 m behind it is seen
// through its surfels, which lose a confirmation a frame and are removed.
TEST(SurfelMap, SurfelsSeenThroughAreRemoved) {
  const CameraIntrinsics K = SmallCamera();
  SurfelMap map(FusedOptions(0.002));
  for (int f = 0; f < 4; ++f)
    map.InsertFrame(Frame(K, Plane(K, 2.0), 0.002, 5, uint64_t(f)), Eigen::Isometry3d::Identity(),
                    K);
  ASSERT_GT(map.NumConfirmed(), 50u);
  for (int f = 4; f < 12; ++f)
    map.InsertFrame(Frame(K, Plane(K, 4.0), 0.002, 5, uint64_t(f)), Eigen::Isometry3d::Identity(),
                    K);
  for (const SurfelValue& s : map.Surfels(true)) EXPECT_GT(s.position.x(), 3.9);
  EXPECT_GT(map.NumConfirmed(), 20u);
}

// Non-finite ranges insert nothing: the frame gives the same map as the frame without them.
TEST(SurfelMap, NonFiniteRangesInsertNothing) {
  const CameraIntrinsics K = SmallCamera();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  PointMap with(FusedOptions(0.002)), without(FusedOptions(0.002));
  size_t bad = 0;
  for (int f = 0; f < 3; ++f) {
    const std::vector<Vector3d> pts = Frame(K, Plane(K, 2.0), 0.002, 9, uint64_t(f));
    std::vector<Vector3d> corrupted, kept;
    for (size_t i = 0; i < pts.size(); ++i) {
      if (i % 7 == 3) {
        corrupted.push_back(pts[i] * (i % 2 ? nan : inf));
        ++bad;
        continue;
      }
      if (i % 11 == 5) corrupted.push_back(Vector3d(nan, pts[i].y(), pts[i].z()));
      corrupted.push_back(pts[i]);
      kept.push_back(pts[i]);
    }
    const InsertStats st = with.InsertFrame(corrupted, Eigen::Isometry3d::Identity(), K);
    without.InsertFrame(kept, Eigen::Isometry3d::Identity(), K);
    EXPECT_EQ(st.invalid, corrupted.size() - kept.size());
  }
  EXPECT_GT(bad, 0u);
  const std::vector<MapPoint> a = with.Points(), b = without.Points();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 50u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position);
    EXPECT_EQ(a[i].normal, b[i].normal);
  }
  for (const MapPoint& p : a) EXPECT_TRUE(p.position.allFinite());
}

// The surfels' normals face the camera and are those of the plane, radius <= r.
TEST(SurfelMap, NormalsAndRadiusOfAPlane) {
  const CameraIntrinsics K = SmallCamera();
  PointMap map(FusedOptions(0.002));
  for (int f = 0; f < 3; ++f)
    map.InsertFrame(Frame(K, Plane(K, 2.0), 0.002, 11, uint64_t(f)), Eigen::Isometry3d::Identity(),
                    K);
  const PointCloud cloud = map.ToCloud();
  ASSERT_GT(cloud.points.size(), 50u);
  ASSERT_EQ(cloud.normals.size(), cloud.points.size());
  ASSERT_EQ(cloud.radii.size(), cloud.points.size());
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    EXPECT_GT(-cloud.normals[i].x(), std::cos(5.0 * 3.14159265358979323846 / 180.0));
    EXPECT_LE(cloud.radii[i], map.options().fused.surfel_size * 1.004f);
    EXPECT_GE(cloud.radii[i], 0.6f * map.options().fused.surfel_size * 0.996f);
    EXPECT_GE(cloud.confidences[i], 2.0f);
  }
}

// A rotated, translated pose gives the same surfels moved by that pose (to the 15 um grid).
TEST(SurfelMap, WorldPoseMovesTheSurfels) {
  const CameraIntrinsics K = SmallCamera();
  SurfelMap a(FusedOptions(0.002)), b(FusedOptions(0.002));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Vector3d(1.25, -0.5, 1.0);
  for (int f = 0; f < 3; ++f) {
    const std::vector<Vector3d> pts = Frame(K, Plane(K, 2.0), 0.002, 13, uint64_t(f));
    a.InsertFrame(pts, Eigen::Isometry3d::Identity(), K);
    b.InsertFrame(pts, T, K);
  }
  const std::vector<SurfelValue> sa = a.Surfels(), sb = b.Surfels();
  ASSERT_GT(sa.size(), 50u);
  // Different block layouts, so compare the sets: mean position and count.
  EXPECT_NEAR(double(sb.size()), double(sa.size()), 0.1 * double(sa.size()));
  Vector3d ma = Vector3d::Zero(), mb = Vector3d::Zero();
  for (const SurfelValue& s : sa) ma += s.position;
  for (const SurfelValue& s : sb) mb += s.position;
  ma /= double(sa.size());
  mb /= double(sb.size());
  EXPECT_NEAR((T * ma - mb).norm(), 0.0, 0.02);
  for (const SurfelValue& s : sb) EXPECT_NEAR((T.inverse() * s.position).x(), 2.0, 0.01);
}

// keep_novel: a plane seen once is new surface that nothing contradicted. Each of its surfels
// is the weighted mean of the k pixels of its 2 cm bin, sigma_s = sigma cos(i) / sqrt(k) <=
// sigma = 2 mm (at 2 m a pixel is 2.2 cm wide, so k <= 4 and sigma_s >= 0.7 mm): with
// keep_max_sigma 2.1 mm every one of them is kept (confirmed, count 1) at the timeout, with
// 0.5 mm none.
TEST(SurfelMap, OnceSeenNovelSurfaceIsKeptWhenItsSigmaIsSmall) {
  const CameraIntrinsics K = SmallCamera();
  for (const double keep : {0.0021, 0.0005}) {
    PointMapOptions o = FusedOptions(0.002);
    o.fused.timeout_frames = 5;
    o.fused.keep_max_sigma = keep;
    SurfelMap map(o);
    map.InsertFrame(Frame(K, Plane(K, 2.0), 0.002, 3, 0), Eigen::Isometry3d::Identity(), K);
    const size_t created = map.NumSurfels();
    ASSERT_GT(created, 50u);
    EXPECT_EQ(map.NumConfirmed(), 0u);
    for (int f = 1; f < 5; ++f) map.InsertFrame({}, Eigen::Isometry3d::Identity(), K);
    EXPECT_EQ(map.NumConfirmed(), 0u);                      // still waiting
    map.InsertFrame({}, Eigen::Isometry3d::Identity(), K);  // frame 5: the timeout
    if (keep > 0.002) {
      EXPECT_EQ(map.NumSurfels(), created);
      EXPECT_EQ(map.NumConfirmed(), created);
      for (const SurfelValue& s : map.Surfels()) {
        EXPECT_TRUE(s.kept);
        EXPECT_EQ(s.count, 1u);
        EXPECT_LE(s.sigma, 0.002 * 1.004);
        EXPECT_NEAR(s.position.x(), 2.0, 5 * 0.002);
      }
    } else {
      EXPECT_EQ(map.NumSurfels(), 0u);
    }
  }
}

// A second frame sees a plane 3 cm behind the first frame's plane: its measurements see
// through the first plane's surfels (3 cm is outside the gate, 3 sqrt(2^2 + 2^2) mm = 8.5 mm),
// which are unconfirmed and so removed at once; its own surfels lie within 2 surfel_size
// (4 cm) of surfels its pixels met, so they are not novel and go at the timeout: nothing is
// kept of either. 10 cm behind, the second plane is novel and kept.
TEST(SurfelMap, ContradictedAndRedundantSurfelsAreNotKept) {
  const CameraIntrinsics K = SmallCamera();
  for (const double behind : {0.03, 0.10}) {
    PointMapOptions o = FusedOptions(0.002);
    o.fused.timeout_frames = 5;
    SurfelMap map(o);
    map.InsertFrame(Frame(K, Plane(K, 2.0), 0.002, 5, 0), Eigen::Isometry3d::Identity(), K);
    const size_t first = map.NumSurfels();
    const SurfelFrameStats st = map.InsertFrame(Frame(K, Plane(K, 2.0 + behind), 0.002, 5, 1),
                                                Eigen::Isometry3d::Identity(), K);
    EXPECT_EQ(st.merged, 0u) << behind;
    EXPECT_GT(st.violations, 0u) << behind;
    EXPECT_EQ(map.NumSurfels(), st.created) << behind;  // every surfel of the first plane gone
    EXPECT_EQ(st.removed, first) << behind;
    const size_t second = st.created;
    for (int f = 2; f <= 6; ++f) map.InsertFrame({}, Eigen::Isometry3d::Identity(), K);
    if (behind < 0.04) {
      EXPECT_EQ(map.NumSurfels(), 0u);
    } else {
      EXPECT_EQ(map.NumConfirmed(), second);
      for (const SurfelValue& s : map.Surfels()) EXPECT_NEAR(s.position.x(), 2.0 + behind, 0.01);
    }
  }
}

// A wall seen obliquely (65 deg from the optical axis, incidence 55-75 deg) projects each
// surfel's disc to a thin ellipse; the splat covers only the pixels whose rays meet the disc,
// so re-observing the wall from the same pose merges into the same surfels: ten frames hold
// at most 5 % more surfels than the first made (measured: 620 -> 635; noisy measurements at
// the gate's edge start the rest), 98 % of them confirmed, and at most 1 % was removed.
TEST(SurfelMap, ObliqueWallSeenAgainIsNotDuplicated) {
  const CameraIntrinsics K = SmallCamera();
  const double a = 65.0 * 3.14159265358979323846 / 180.0;
  const Vector3d n(-std::cos(a), std::sin(a), 0.0), p0(3.0, 0.0, 0.0);
  auto wall = [&](int u, int v) {
    const Vector3d d = K.UnitRay(u, v);
    return n.dot(p0) / n.dot(d);
  };
  SurfelMap map(FusedOptions(0.002));
  size_t first = 0, removed = 0;
  for (int f = 0; f < 10; ++f) {
    const SurfelFrameStats st =
        map.InsertFrame(Frame(K, wall, 0.002, 21, uint64_t(f)), Eigen::Isometry3d::Identity(), K);
    if (f == 0) first = st.created;
    removed += st.removed;
  }
  ASSERT_GT(first, 100u);
  EXPECT_LE(double(map.NumSurfels()), 1.05 * double(first));
  EXPECT_GE(double(map.NumConfirmed()), 0.98 * double(map.NumSurfels()));
  EXPECT_LE(double(removed), 0.01 * double(first));
}

// The merges of a frame worked out per surfel: the plane x = 4 m without noise, where each 2 cm
// surfel sees one pixel (PlaneErrorShrinksAsSigmaOverSqrtN), then the same rays 5 mm longer
// (within the 4.2 cm gate), then 10 cm longer (beyond it), then again. Frame 2: every pixel
// merges into its own surfel, which moves along its ray to the weighted mean,
// x = 4 + 0.005 ray.x w / (1 / sigma_1^2 + w) with w = 1 / (sigma ray.x)^2 (to the 0.1 % the
// offset tilts the normal), and its sigma falls by sqrt(2). Frame 3: every pixel sees through
// its surfel (confirmed by two frames): all 768 lose their confirmation, 768 novel surfels start
// 10 cm behind. Frame 4: the first surfels, seen through again, are removed; the pixels still
// meet them first, so 768 more start behind. The same for 1, 2 and 3 threads.
TEST(SurfelMap, MergesOfAFrameWorkedOutPerSurfel) {
  const CameraIntrinsics K = SmallCamera();
  const double d = 4.0, sigma = 0.01;
  const size_t pixels = size_t(K.width) * size_t(K.height);
  auto offset = [&](double delta) {
    return [K, d, delta](int u, int v) { return d / K.UnitRay(u, v).x() + delta; };
  };
  const double f = K.Focal();
  auto ray_of = [&](const Vector3d& p) {  // the unit ray of the pixel a point projects to
    const int u = int(std::lround(K.width / 2.0 - f * p.y() / p.x() - 0.5));
    const int v = int(std::lround(K.height / 2.0 - f * p.z() / p.x() - 0.5));
    return K.UnitRay(u, v);
  };
  std::vector<std::vector<SurfelValue>> maps;
  for (const int threads : {1, 2, 3}) {
    PointMapOptions o = FusedOptions(sigma);
    o.fused.threads = threads;
    SurfelMap map(o);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    SurfelFrameStats st = map.InsertFrame(Frame(K, offset(0.0), 0.0, 1, 0), I, K);
    EXPECT_EQ(st.created, pixels);
    EXPECT_EQ(st.merged, 0u);
    const std::vector<SurfelValue> first = map.Surfels(true);
    ASSERT_EQ(first.size(), pixels);
    for (const SurfelValue& s : first) {  // sigma along the normal, as bfloat16 (8 bits)
      EXPECT_NEAR(s.position.x(), d, 1e-5);
      EXPECT_NEAR(s.sigma, sigma * ray_of(s.position).x(), 0.004 * s.sigma);
    }
    st = map.InsertFrame(Frame(K, offset(0.005), 0.0, 1, 1), I, K);
    EXPECT_EQ(st.merged, pixels);
    EXPECT_EQ(st.created, 0u);
    EXPECT_EQ(st.violations, 0u);
    EXPECT_EQ(st.conflicting, 0u);
    EXPECT_EQ(map.NumConfirmed(), pixels);
    const std::vector<SurfelValue> second = map.Surfels(true);
    ASSERT_EQ(second.size(), pixels);
    for (size_t i = 0; i < pixels; ++i) {
      const SurfelValue& s = second[i];
      const Vector3d ray = ray_of(s.position);
      const double W1 = 1.0 / (first[i].sigma * first[i].sigma);
      const double w = 1.0 / (sigma * ray.x() * sigma * ray.x());
      const double x = d + 0.005 * ray.x() * w / (W1 + w);
      EXPECT_NEAR(s.position.x(), x, 1.5e-5) << i;
      EXPECT_NEAR((s.position - (s.position.x() / ray.x()) * ray).norm(), 0.0, 1.5e-5) << i;
      EXPECT_NEAR(s.sigma, 1.0 / std::sqrt(W1 + w), 0.005 * s.sigma) << i;
      EXPECT_NEAR(s.sigma * std::sqrt(2.0), first[i].sigma, 0.01 * first[i].sigma) << i;
      EXPECT_EQ(s.count, 2u);
    }
    st = map.InsertFrame(Frame(K, offset(0.10), 0.0, 1, 2), I, K);
    EXPECT_EQ(st.merged, 0u);
    EXPECT_EQ(st.violations, pixels);
    EXPECT_EQ(st.created, pixels);
    EXPECT_EQ(st.removed, 0u);
    EXPECT_EQ(map.NumConfirmed(), 0u);
    EXPECT_EQ(map.NumSurfels(), 2 * pixels);
    st = map.InsertFrame(Frame(K, offset(0.10), 0.0, 1, 3), I, K);
    EXPECT_EQ(st.violations, pixels);
    EXPECT_EQ(st.removed, pixels);
    EXPECT_EQ(st.created, pixels);
    EXPECT_EQ(map.NumSurfels(), 2 * pixels);
    for (const SurfelValue& s : map.Surfels(true)) {
      const Vector3d ray = ray_of(s.position);
      EXPECT_NEAR(s.position.norm(), d / ray.x() + 0.10, 1e-4);
      EXPECT_EQ(s.count, 1u);
    }
    maps.push_back(map.Surfels(true));
  }
  for (size_t t = 1; t < maps.size(); ++t) {
    ASSERT_EQ(maps[t].size(), maps[0].size());
    for (size_t i = 0; i < maps[0].size(); ++i) {
      EXPECT_EQ(maps[t][i].position, maps[0][i].position);
      EXPECT_EQ(maps[t][i].sigma, maps[0][i].sigma);
    }
  }
}

// Same frames, same bytes, whatever the thread count: the synthetic furnished room, six poses.
TEST(SurfelMap, SameSurfelsWithOneTwoOrThreeThreads) {
  CameraIntrinsics K;
  K.width = 160;
  K.height = 120;
  K.hfov = 60.0 * 3.14159265358979323846 / 180.0;
  const testing::SyntheticRoom room;
  std::vector<std::vector<Vector3d>> frames;
  std::vector<Eigen::Isometry3d> poses;
  for (const Pose& p : testing::WalkPoses(6)) {
    frames.push_back(BackProject(room.Render(K, p)));
    poses.push_back(p.ToIsometry());
  }
  std::vector<std::vector<SurfelValue>> maps;
  for (const int threads : {1, 2, 3}) {
    PointMapOptions o = FusedOptions(0.003);
    o.fused.surfel_size = 0.03;
    o.fused.threads = threads;
    SurfelMap map(o);
    for (size_t f = 0; f < frames.size(); ++f) map.InsertFrame(frames[f], poses[f], K);
    maps.push_back(map.Surfels(true));
    EXPECT_GE(map.Bytes(), map.NumSurfels() * SurfelMap::kSurfelBytes + map.ScratchBytes());
  }
  ASSERT_GT(maps[0].size(), 1000u);
  for (size_t t = 1; t < maps.size(); ++t) {
    ASSERT_EQ(maps[t].size(), maps[0].size());
    for (size_t i = 0; i < maps[0].size(); ++i) {
      EXPECT_EQ(maps[t][i].position, maps[0][i].position);
      EXPECT_EQ(maps[t][i].normal, maps[0][i].normal);
      EXPECT_EQ(maps[t][i].sigma, maps[0][i].sigma);
      EXPECT_EQ(maps[t][i].radius, maps[0][i].radius);
      EXPECT_EQ(maps[t][i].count, maps[0][i].count);
    }
  }
}

// Two maps fed the same frames, one on the fast paths and one on the reference paths, hold the
// same surfels bit for bit.
void ExpectSameSurfels(const SurfelMap& fast, const SurfelMap& reference) {
  const std::vector<SurfelValue> a = fast.Surfels(true), b = reference.Surfels(true);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << i;
    EXPECT_EQ(a[i].normal, b[i].normal) << i;
    EXPECT_EQ(a[i].sigma, b[i].sigma) << i;
    EXPECT_EQ(a[i].radius, b[i].radius) << i;
    EXPECT_EQ(a[i].count, b[i].count) << i;
    EXPECT_EQ(a[i].range, b[i].range) << i;
    EXPECT_EQ(a[i].confirmed, b[i].confirmed) << i;
    EXPECT_EQ(a[i].kept, b[i].kept) << i;
  }
}

void ExpectSameStats(const SurfelFrameStats& a, const SurfelFrameStats& b) {
  EXPECT_EQ(a.invalid, b.invalid);
  EXPECT_EQ(a.unusable, b.unusable);
  EXPECT_EQ(a.merged, b.merged);
  EXPECT_EQ(a.conflicting, b.conflicting);
  EXPECT_EQ(a.violations, b.violations);
  EXPECT_EQ(a.created, b.created);
  EXPECT_EQ(a.removed, b.removed);
  EXPECT_EQ(a.kept, b.kept);
}

// A wall at 3 m, mapped in three frames; then a box whose face at 1 m spans |y|, |z| < 0.5 m
// stands in front of it (at 1 m, 160 x 120 at 60 deg: u 11 .. 149 and every row). The wall's
// surfels behind the box lie 2 m behind everything measured around them, far beyond any gate
// (the margin at 1 m is under 0.3 m): they are rejected before their normal is decoded, and the
// frames give the same surfels, stats and surfels in view as the reference, which decodes and
// tests every one of them. None of the hidden wall is lost: the box's pixels lie in front of it
// (new surfels, not violations): no surfel is removed.
TEST(SurfelMap, EarlyOcclusionCullingKeepsEverySurfelThatAPixelSees) {
  CameraIntrinsics K;
  K.width = 160;
  K.height = 120;
  K.hfov = 60.0 * 3.14159265358979323846 / 180.0;
  K.max_range = 10.0;
  const auto wall = [&](int u, int v) { return 3.0 / K.UnitRay(u, v).x(); };
  const auto box = [&](int u, int v) {
    const Vector3d ray = K.UnitRay(u, v);
    const Vector3d at = ray / ray.x();  // where the ray crosses x = 1
    return std::abs(at.y()) < 0.5 && std::abs(at.z()) < 0.5 ? 1.0 / ray.x() : wall(u, v);
  };
  PointMapOptions o = FusedOptions(0.003);
  o.fused.surfel_size = 0.03;
  SurfelMap fast(o), reference(o);
  reference.SetFastPaths(false);
  size_t wall_surfels = 0, culled = 0;
  for (int f = 0; f < 6; ++f) {
    const std::vector<Vector3d> pts =
        Frame(K, f < 3 ? std::function<double(int, int)>(wall) : box, 0.003, 7, uint64_t(f));
    const SurfelFrameStats a = fast.InsertFrame(pts, Eigen::Isometry3d::Identity(), K);
    const SurfelFrameStats b = reference.InsertFrame(pts, Eigen::Isometry3d::Identity(), K);
    ExpectSameStats(a, b);
    ExpectSameSurfels(fast, reference);
    EXPECT_EQ(fast.LastVisible(), reference.LastVisible());
    EXPECT_EQ(reference.LastEarlyCulled(), 0u);
    if (f == 2) {
      EXPECT_EQ(fast.LastEarlyCulled(), 0u);  // nothing hides the wall
      for (const SurfelValue& s : fast.Surfels(true))
        wall_surfels += std::abs(s.position.x() - 3.0) < 0.05;
      EXPECT_EQ(wall_surfels, fast.NumSurfels());
    }
    if (f >= 3) {
      culled += fast.LastEarlyCulled();
      EXPECT_EQ(a.removed, 0u);  // nothing hidden is lost
    }
  }
  ASSERT_GT(wall_surfels, 1000u);
  EXPECT_GT(culled, 3 * 100u);  // each box frame rejects a few hundred at least
  size_t wall_after = 0;
  for (const SurfelValue& s : fast.Surfels(true))
    wall_after += std::abs(s.position.x() - 3.0) < 0.05;
  EXPECT_GE(wall_after, wall_surfels);  // (more: the wall beside the box is seen at its edges)
}

// The fast paths against the reference on the synthetic furnished room (tables, a cupboard
// and a sofa hide parts of the walls as the camera walks): the same surfels and stats every
// frame, with some surfels rejected early.
TEST(SurfelMap, FastPathsMatchTheReferenceInTheFurnishedRoom) {
  CameraIntrinsics K;
  K.width = 160;
  K.height = 120;
  K.hfov = 60.0 * 3.14159265358979323846 / 180.0;
  const testing::SyntheticRoom room;
  PointMapOptions o = FusedOptions(0.003);
  o.fused.surfel_size = 0.03;
  SurfelMap fast(o), reference(o);
  reference.SetFastPaths(false);
  size_t culled = 0;
  for (const Pose& p : testing::WalkPoses(11)) {
    const std::vector<Vector3d> pts = BackProject(room.Render(K, p));
    ExpectSameStats(fast.InsertFrame(pts, p.ToIsometry(), K),
                    reference.InsertFrame(pts, p.ToIsometry(), K));
    ExpectSameSurfels(fast, reference);
    culled += fast.LastEarlyCulled();
  }
  EXPECT_GT(fast.NumSurfels(), 1000u);
  EXPECT_GT(culled, 0u);
}

}  // namespace
}  // namespace ceilsim
