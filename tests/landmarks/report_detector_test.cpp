#include "ceilsim/landmarks/report_detector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/landmarks/landmark_detector.h"
#include "synthetic_scene.h"

namespace ceilsim {
namespace {

const double kS = std::sqrt(0.5);
const Eigen::Vector3d kVertex(3.0, 0.2, -1.0);  // two walls and the floor, camera at origin

test::RayCast RoomCorner() {
  return test::ConvexRoom({{{kS, kS, 0}, kS * (kVertex.x() + kVertex.y())},
                           {{kS, -kS, 0}, kS * (kVertex.x() - kVertex.y())},
                           {{0, 0, -1}, -kVertex.z()}});
}
Measurement Shoot(const test::RayCast& scene) { return test::Render(CameraIntrinsics{}, {}, scene); }
Measurement Flat() { return Shoot(test::ConvexRoom({{{1, 0, 0}, 3.0}})); }

size_t NearVertex(const std::vector<Landmark>& ls, double radius) {
  size_t n = 0;
  for (const Landmark& l : ls) n += (l.point - kVertex).norm() < radius;
  return n;
}

TEST(ReportDetector, FindsTheRoomCornerAndNothingOnAFlatWall) {
  const std::vector<Landmark> found = DetectReportLandmarks(Shoot(RoomCorner()), {});
  EXPECT_GE(NearVertex(found, 0.05), 1u);
  for (const Landmark& l : found) {
    // Cross products of unit vectors: |h| = sin of the bend, at most 1.
    EXPECT_LE(l.descriptor[0].norm(), 1.0 + 1e-9);
    EXPECT_GT(l.score, 0.5);
  }
  EXPECT_TRUE(DetectReportLandmarks(Flat(), {}).empty());
  // A vertical wall edge alone bends only the horizontal pair: no landmark along it.
  for (const Landmark& l : found) EXPECT_LT(l.point.z(), -0.8) << l.u << "," << l.row;
}

TEST(ReportDetector, KeepScaleMultipliesByTheNeighbourDistances) {
  const Measurement m = Shoot(RoomCorner());
  ReportOptions unit, scaled;
  unit.threshold = 0.3;
  scaled.keep_scale = true;
  scaled.threshold = 0.0;  // keep everything that bends at all, then compare pixel by pixel
  const std::vector<Landmark> a = DetectReportLandmarks(m, unit);
  const std::vector<Landmark> b = DetectReportLandmarks(m, scaled);
  ASSERT_FALSE(a.empty());
  const CameraIntrinsics& K = m.intrinsics;
  auto P = [&](int u, int row) -> Eigen::Vector3d {
    return double(m.range.at(u, row)) * K.UnitRay(u, row);
  };
  size_t compared = 0;
  for (const Landmark& la : a)
    for (const Landmark& lb : b)
      if (la.u == lb.u && la.row == lb.row) {
        const Eigen::Vector3d p = P(la.u, la.row);
        const double lr = (P(la.u - 1, la.row) - p).norm() * (P(la.u + 1, la.row) - p).norm();
        EXPECT_NEAR(lb.descriptor[0].norm(), la.descriptor[0].norm() * lr, 1e-9);
        ++compared;
      }
  EXPECT_EQ(compared, a.size());
}

TEST(ReportDetector, StepAndSmoothingSuppressNoise) {
  Measurement m = Flat();
  test::AddNoise(&m, 0.003, 11);
  DetectorOptions o = DetectorOptions::FaithfulReport();
  const size_t raw = DetectLandmarks(m, o).size();
  o.report.step = 4;
  const size_t stepped = DetectLandmarks(m, o).size();
  o.smoothing.method = Smoothing::kMedian;
  o.smoothing.size = 5;
  const size_t smoothed = DetectLandmarks(m, o).size();
  // 3 mm noise against 1.1 cm pixel spacing at 3 m: step 1 fires all over the flat wall.
  EXPECT_GT(raw, 1000u);
  EXPECT_LT(stepped * 10, raw);
  EXPECT_LT(smoothed * 10, stepped + 10);
  std::printf("flat wall, 3 mm noise: step 1 %zu, step 4 %zu, step 4 + median 5x5 %zu\n", raw,
              stepped, smoothed);
}

TEST(ReportDetector, MedianRemovesIsolatedSpikes) {
  Measurement m = Flat();
  // 1 cm spikes against 1.1 cm pixel spacing bend both neighbour pairs by ~84 degrees.
  for (int k = 0; k < 40; ++k) m.range.at(20 + 7 * k, 30 + 4 * k) += (k % 2 ? 0.01f : -0.01f);
  DetectorOptions o = DetectorOptions::FaithfulReport();
  EXPECT_GE(DetectLandmarks(m, o).size(), 40u);  // each spike and its neighbours fire
  o.smoothing.method = Smoothing::kMedian;
  EXPECT_TRUE(DetectLandmarks(m, o).empty());
}

TEST(ReportDetector, LargerStepWidensTheResponseAroundTheVertex) {
  const Measurement m = Shoot(RoomCorner());
  ReportOptions o;
  const size_t one = NearVertex(DetectReportLandmarks(m, o), 0.3);
  o.step = 3;
  const size_t three = NearVertex(DetectReportLandmarks(m, o), 0.3);
  EXPECT_GT(three, one);
}

TEST(ReportDetector, Validate) {
  ReportOptions o;
  o.step = 0;
  EXPECT_THROW(o.Validate("test"), InputError);
  o.step = 2;
  o.threshold = -1;
  EXPECT_THROW(o.Validate("test"), InputError);
}

}  // namespace
}  // namespace ceilsim
