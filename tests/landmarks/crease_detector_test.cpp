#include "ceilsim/landmarks/crease_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "ceilsim/core/error.h"
#include "ceilsim/landmarks/landmark_detector.h"
#include "synthetic_scene.h"

namespace ceilsim {
namespace {

using test::Plane;
const double kS = std::sqrt(0.5);
// The vertical edge of every corner scene: x = 3, y = 0.2 (camera at the origin, looking +x).
const Eigen::Vector2d kEdge(3.0, 0.2);

// Two walls at +-45 degrees to the view meeting in a concave (room-inside) vertical edge.
test::RayCast ConcaveCorner() {
  return test::ConvexRoom(
      {{{kS, kS, 0}, kS * (kEdge.x() + kEdge.y())}, {{kS, -kS, 0}, kS * (kEdge.x() - kEdge.y())}});
}
// The same edge pointing towards the camera: a solid wedge.
test::RayCast ConvexCorner() {
  return test::WedgeInRoom({{kS, -kS, 0}, kS * (kEdge.x() - kEdge.y())},
                           {{kS, kS, 0}, kS * (kEdge.x() + kEdge.y())}, {});
}
test::RayCast FlatWall() { return test::ConvexRoom({{{1, 0, 0}, 3.0}}); }

Measurement Shoot(const test::RayCast& scene, Pose pose = {}) {
  return test::Render(CameraIntrinsics{}, pose, scene);
}

TEST(CreaseDetector, ConcaveCornerGivesOneLandmarkPerHeightBandOnTheEdge) {
  const std::vector<Landmark> found = DetectCreaseLandmarks(Shoot(ConcaveCorner()), {});
  // The image sees the edge from z = -1.38 to 1.38 m (3.2 m away, vertical half-angle 23.4 deg);
  // the 7-row windows lose ~3 rows at each end, so the bands -1.25 .. 1.25 m are the most.
  ASSERT_GE(found.size(), 9u);
  ASSERT_LE(found.size(), 11u);
  std::set<long> levels;
  for (const Landmark& l : found) {
    EXPECT_LT(test::DistanceToVertical(l.point, kEdge), 0.02);
    EXPECT_LT(test::DistanceToVertical(l.point, kEdge), 1e-3);  // exact data: sub-millimetre
    const double k = l.point.z() / 0.25;
    EXPECT_NEAR(k, std::round(k), 1e-9);
    EXPECT_TRUE(levels.insert(std::lround(k)).second) << "two landmarks in band " << k;
    EXPECT_FALSE(l.convex);
    EXPECT_NEAR(l.score, kPi / 2, 1e-3);  // the walls meet at 90 degrees
    EXPECT_NEAR(l.direction.z(), 1.0, 1e-6);
    // Descriptor: the two wall normals, facing the camera.
    EXPECT_NEAR(l.descriptor[0].dot(Eigen::Vector3d(-kS, -kS, 0)), 1.0, 1e-4);
    EXPECT_NEAR(l.descriptor[1].dot(Eigen::Vector3d(-kS, kS, 0)), 1.0, 1e-4);
    EXPECT_NEAR(l.u, 159.5 - 0.2 / 3.0 * CameraIntrinsics{}.Focal(), 1.0);
  }
}

TEST(CreaseDetector, OneLandmarkPerClusterLiesWithinTwoCentimetresOfTheEdge) {
  CreaseOptions o;
  o.band_height = 0.0;
  for (const auto& [name, scene, convex] : {std::tuple{"concave", ConcaveCorner(), false},
                                            std::tuple{"convex", ConvexCorner(), true}}) {
    const std::vector<Landmark> found = DetectCreaseLandmarks(Shoot(scene), o);
    ASSERT_EQ(found.size(), 1u) << name;
    EXPECT_LT(test::DistanceToVertical(found[0].point, kEdge), 0.02) << name;
    EXPECT_EQ(found[0].convex, convex) << name;
    EXPECT_NEAR(std::abs(found[0].point.z()), 0.0, 0.1) << name;  // the middle of the edge
  }
}

TEST(CreaseDetector, FlatWallGivesNothing) {
  EXPECT_TRUE(DetectCreaseLandmarks(Shoot(FlatWall()), {}).empty());
  // Nor with 5 mm of depth noise.
  Measurement m = Shoot(FlatWall());
  test::AddNoise(&m, 0.005, 7);
  EXPECT_TRUE(DetectCreaseLandmarks(m, {}).empty());
}

TEST(CreaseDetector, RoomCornerIgnoresFloorAndCeilingJunctions) {
  // Walls, floor at z = 0 and ceiling at z = 2.5, camera 1.2 m up: the wall/floor and
  // wall/ceiling junctions are creases too, but horizontal ones.
  const auto room = test::ConvexRoom({{{kS, kS, 0}, kS * (kEdge.x() + kEdge.y())},
                                      {{kS, -kS, 0}, kS * (kEdge.x() - kEdge.y())},
                                      {{0, 0, -1}, 0.0},
                                      {{0, 0, 1}, 2.5}});
  Pose pose;
  pose.position = {0, 0, 1.2};
  const Measurement m = Shoot(room, pose);
  const std::vector<Landmark> found = DetectCreaseLandmarks(m, {});
  ASSERT_GE(found.size(), 6u);
  for (const Landmark& l : found) {
    EXPECT_LT(test::DistanceToVertical(l.point, kEdge), 0.02);
    EXPECT_GT(l.point.z(), -1.2 + 0.05);  // not on the floor junction
  }
}

TEST(CreaseDetector, GravityTestRejectsASteepHorizontalJunction) {
  // A corridor: wall y = 0.5 on the left, floor 1.5 m below. Their junction runs along the
  // view, so in the image it is a steep line (slope 3) from the centre to the lower left,
  // and the side windows fit the wall and the floor cleanly: a 90-degree crease, but level.
  const Measurement m = Shoot(test::ConvexRoom({{{0, 1, 0}, 0.5}, {{0, 0, -1}, 1.5}}));
  EXPECT_TRUE(DetectCreaseLandmarks(m, {}).empty());
  CreaseOptions any;
  any.gravity = Eigen::Vector3d::Zero();
  const std::vector<Landmark> level = DetectCreaseLandmarks(m, any);
  ASSERT_FALSE(level.empty());
  for (const Landmark& l : level) {
    EXPECT_NEAR(l.point.y(), 0.5, 0.02);
    EXPECT_NEAR(l.point.z(), -1.5, 0.02);
    EXPECT_NEAR(std::abs(l.direction.x()), 1.0, 1e-3);
  }
}

TEST(CreaseDetector, ShadowBorderIsNotACornerButTheNearEdgeIs) {
  // A panel x = 2 for y > 0.3 in front of a wall turned 30 degrees: the panel's edge is a
  // depth discontinuity whose two sides have different normals. The far side (the shadow
  // border on the wall) is no corner; the near side is the panel's own edge, a convex corner
  // whose second face is hidden (a silhouette).
  const Eigen::Vector3d n(std::cos(0.5236), std::sin(0.5236), 0.0);
  const test::RayCast scene = [n](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    if (d.x() > 1e-12) {
      const double t = (2.0 - o.x()) / d.x();
      if (o.y() + t * d.y() > 0.3) return t;
    }
    return test::Leave(n, 4.0, o, d);
  };
  const Measurement m = Shoot(scene);
  ASSERT_GT(m.range.at(0, 120), 0.0f);
  const std::vector<Landmark> found = DetectCreaseLandmarks(m, {});
  ASSERT_GE(found.size(), 5u);
  for (const Landmark& l : found) {
    EXPECT_LT(test::DistanceToVertical(l.point, {2.0, 0.3}), 0.01);  // half a pixel at 2 m
    EXPECT_TRUE(l.convex);
    EXPECT_NEAR(l.descriptor[0].x(), -1.0, 1e-6);  // the panel faces the camera, on the left
    EXPECT_EQ(l.descriptor[1].norm(), 0.0);        // the hidden face
  }
  CreaseOptions no_silhouettes;
  no_silhouettes.silhouettes = false;
  EXPECT_TRUE(DetectCreaseLandmarks(m, no_silhouettes).empty());
}

// The panel-in-front-of-a-slanted-wall scene of the test above.
test::RayCast PanelBeforeSlantedWall() {
  const Eigen::Vector3d n(std::cos(0.5236), std::sin(0.5236), 0.0);
  return [n](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    if (d.x() > 1e-12) {
      const double t = (2.0 - o.x()) / d.x();
      if (o.y() + t * d.y() > 0.3) return t;
    }
    return test::Leave(n, 4.0, o, d);
  };
}

TEST(CreaseDetector, SilhouetteWithFlyingPixelsAndRaggedBorderIsStillFound) {
  // The panel edge (2, 0.3) with Kinect-like corruption: rays jittered by 0.8 px (the border
  // column moves from row to row), flying pixels or holes on the far side of the border, and
  // axial noise with disparity quantisation.
  Measurement m = test::RenderJittered(CameraIntrinsics{}, {}, PanelBeforeSlantedWall(), 0.8, 5);
  test::AddFlyingPixels(&m, 0.1, 5);
  test::AddKinectDepthNoise(&m, 5);
  // The border column (from u = 100, where the panel is at ~2.05 m, the first pixel beyond
  // the panel in the row; the exact border is at u = 118.4) varies by row:
  // ragged, as the test needs; many of those pixels are flying (the wall is at ~4.46 m).
  std::set<int> border_columns;
  int flying = 0;
  for (int row = 0; row < m.range.height; ++row)
    for (int u = 100; u < m.range.width; ++u) {
      const float b = m.range.at(u, row);
      if (b > 2.2f) {
        if (u >= 115) border_columns.insert(u);  // (the top and bottom rows see > 2.2 m)
        flying += b < 4.2f;
        break;
      }
    }
  ASSERT_GE(border_columns.size(), 4u);  // 117..121 with this seed
  ASSERT_GE(flying, 30);

  // Windows that must end at the border pixel (no gap) lose nearly every row of the edge.
  DetectorOptions no_gap;
  no_gap.crease.band_height = 0.0;
  no_gap.crease.silhouette_gap = 0;
  EXPECT_LE(DetectLandmarks(m, no_gap).size(), 0u);
  // The default detector (median 3x3, gap 2) finds the edge along its height, one landmark per
  // 0.25 m band: the image sees z = -0.86 .. 0.86 m at 2 m, so 5..7 bands.
  const std::vector<Landmark> found = DetectLandmarks(m, {});
  ASSERT_GE(found.size(), 5u);
  ASSERT_LE(found.size(), 7u);
  for (const Landmark& l : found) {
    EXPECT_LT(test::DistanceToVertical(l.point, {2.0, 0.3}), 0.02);  // 3 pixels at 2 m
    EXPECT_TRUE(l.convex);
    EXPECT_NEAR(l.descriptor[0].x(), -1.0, 0.05);  // the panel's normal
  }
}

TEST(CreaseDetector, FlatWallsWithKinectLikeNoiseGiveNothing) {
  // A wall facing the camera at 3 m and one turned 50 degrees (at 3 m on the axis, 2..5 m
  // across the image): with disparity quantisation the turned wall is a staircase of 2.6 cm
  // terraces; with jitter, axial noise and dropouts no window may fold into a crease.
  const Eigen::Vector3d turned(std::cos(0.8727), std::sin(0.8727), 0.0);
  for (const auto& [name, scene] :
       {std::pair{"facing", FlatWall()},
        std::pair{"turned", test::ConvexRoom({{turned, 3.0 * turned.x()}})}}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      Measurement m = test::RenderJittered(CameraIntrinsics{}, {}, scene, 0.8, seed);
      test::AddKinectDepthNoise(&m, seed);
      EXPECT_TRUE(DetectLandmarks(m, {}).empty()) << name << " seed " << seed;
    }
  }
}

TEST(CreaseDetector, NoisyCornerStaysPrecise) {
  Measurement m = Shoot(ConcaveCorner());
  test::AddNoise(&m, 0.005, 3);
  const std::vector<Landmark> found = DetectCreaseLandmarks(m, {});
  ASSERT_GE(found.size(), 5u);
  for (const Landmark& l : found) EXPECT_LT(test::DistanceToVertical(l.point, kEdge), 0.02);
}

TEST(CreaseDetector, SameLandmarksForAnyThreadCount) {
  // A room with a concave corner, a convex wedge and a panel's silhouette under the Kinect-like
  // corruption (jitter, flying pixels, axial noise, quantisation, dropout): the smoothing and
  // the crease rows split over 1 to 4 threads give the same landmarks, bit for bit.
  const test::RayCast scenes[] = {ConcaveCorner(), ConvexCorner(), PanelBeforeSlantedWall()};
  size_t total = 0;
  for (const test::RayCast& scene : scenes)
    for (uint64_t seed = 1; seed <= 2; ++seed) {
      Measurement m = test::RenderJittered(CameraIntrinsics{}, {}, scene, 0.8, seed);
      test::AddFlyingPixels(&m, 0.1, seed);
      test::AddKinectDepthNoise(&m, seed);
      DetectorOptions o;
      o.threads = 1;
      const std::vector<Landmark> one = DetectLandmarks(m, o);
      total += one.size();
      for (int threads : {2, 3, 4}) {
        o.threads = threads;
        const std::vector<Landmark> got = DetectLandmarks(m, o);
        ASSERT_EQ(got.size(), one.size()) << threads << " threads";
        for (size_t i = 0; i < got.size(); ++i) {
          EXPECT_EQ(got[i].u, one[i].u);
          EXPECT_EQ(got[i].row, one[i].row);
          EXPECT_EQ(got[i].point, one[i].point);
          EXPECT_EQ(got[i].descriptor[0], one[i].descriptor[0]);
          EXPECT_EQ(got[i].descriptor[1], one[i].descriptor[1]);
          EXPECT_EQ(got[i].direction, one[i].direction);
          EXPECT_EQ(got[i].score, one[i].score);
          EXPECT_EQ(got[i].convex, one[i].convex);
        }
      }
    }
  EXPECT_GE(total, 15u);  // the scenes do hold corners
}

TEST(CreaseDetector, SkippingCoplanarWindowsGivesTheSameLandmarks) {
  // The corner, wedge and panel scenes under the Kinect-like corruption at three jitter levels
  // and several seeds, smoothed as DetectLandmarks does: with and without skip_coplanar the
  // same landmarks bit for bit, while most fits are skipped.
  const test::RayCast scenes[] = {ConcaveCorner(), ConvexCorner(), PanelBeforeSlantedWall(),
                                  FlatWall()};
  size_t total = 0;
  CreaseStats with{}, without{};
  for (const test::RayCast& scene : scenes)
    for (const double jitter : {0.0, 0.5, 1.0})
      for (uint64_t seed = 1; seed <= 3; ++seed) {
        Measurement m = test::RenderJittered(CameraIntrinsics{}, {}, scene, jitter, seed);
        test::AddFlyingPixels(&m, 0.1, seed);
        test::AddKinectDepthNoise(&m, seed);
        const DetectorOptions d;
        const Measurement smoothed{m.intrinsics, SmoothRange(m.range, d.smoothing, 1)};
        CreaseOptions o = d.crease;
        o.skip_coplanar = false;
        CreaseStats a, b;
        const std::vector<Landmark> one = DetectCreaseLandmarks(smoothed, o, 1, &a);
        o.skip_coplanar = true;
        const std::vector<Landmark> got = DetectCreaseLandmarks(smoothed, o, 2, &b);
        EXPECT_EQ(a.coplanar_skips, 0u);
        EXPECT_EQ(a.crease_pixels, b.crease_pixels);
        without.fits += a.fits, with.fits += b.fits, with.coplanar_skips += b.coplanar_skips;
        with.crease_pixels += b.crease_pixels;
        total += one.size();
        ASSERT_EQ(got.size(), one.size()) << "jitter " << jitter << " seed " << seed;
        for (size_t i = 0; i < got.size(); ++i) {
          EXPECT_EQ(got[i].u, one[i].u);
          EXPECT_EQ(got[i].row, one[i].row);
          EXPECT_EQ(got[i].point, one[i].point);
          EXPECT_EQ(got[i].descriptor[0], one[i].descriptor[0]);
          EXPECT_EQ(got[i].descriptor[1], one[i].descriptor[1]);
          EXPECT_EQ(got[i].direction, one[i].direction);
          EXPECT_EQ(got[i].score, one[i].score);
          EXPECT_EQ(got[i].convex, one[i].convex);
        }
      }
  EXPECT_GE(total, 20u);                                   // the scenes do hold corners
  EXPECT_GT(with.coplanar_skips, with.crease_pixels / 2);  // most pixels need no fit
  EXPECT_LT(2 * with.fits, without.fits);
  std::printf("skipped %zu of %zu crease pixels; fits %zu against %zu\n", with.coplanar_skips,
              with.crease_pixels, with.fits, without.fits);
}

TEST(CreaseDetector, DetectLandmarksDispatchesAndValidates) {
  DetectorOptions o;
  EXPECT_EQ(o.method, DetectorMethod::kCrease);
  EXPECT_EQ(o.smoothing.method, Smoothing::kMedian);
  o.smoothing.method = Smoothing::kNone;
  EXPECT_EQ(DetectLandmarks(Shoot(ConcaveCorner()), o).size(),
            DetectCreaseLandmarks(Shoot(ConcaveCorner()), o.crease).size());
  EXPECT_EQ(DetectorOptions::FaithfulReport().method, DetectorMethod::kReport);
  EXPECT_EQ(DetectorOptions::FaithfulReport().smoothing.method, Smoothing::kNone);
  o.crease.window_cols = 1;
  EXPECT_THROW(o.Validate("test"), InputError);
  o = {};
  o.crease.max_tilt = 2.0;
  EXPECT_THROW(o.Validate("test"), InputError);
  EXPECT_EQ(ParseDetectorMethod("report", "x"), DetectorMethod::kReport);
  EXPECT_THROW(ParseDetectorMethod("harris", "x"), InputError);
}

}  // namespace
}  // namespace ceilsim
