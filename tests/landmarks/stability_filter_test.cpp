#include "ceilsim/landmarks/stability_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "synthetic_scene.h"

namespace ceilsim {
namespace {

const double kS = std::sqrt(0.5);

TEST(StabilityFilter, KeepsTheCornerDropsTheNoise) {
  const Eigen::Vector3d vertex(3.0, 0.2, -1.0);
  const auto room = test::ConvexRoom({{{kS, kS, 0}, kS * (vertex.x() + vertex.y())},
                                      {{kS, -kS, 0}, kS * (vertex.x() - vertex.y())},
                                      {{0, 0, -1}, 1.0}});
  Pose a, b;
  b.position = {0.05, 0.0, 0.0};  // 5 cm forward
  const CameraIntrinsics K;
  Measurement ma = test::Render(K, a, room), mb = test::Render(K, b, room);
  const Eigen::Isometry3d b_from_a = b.ToIsometry().inverse() * a.ToIsometry();

  DetectorOptions o = DetectorOptions::FaithfulReport();
  const std::vector<Landmark> clean = DetectStableLandmarks(ma, mb, b_from_a, o);
  size_t at_vertex = 0;
  for (const Landmark& l : clean) at_vertex += (l.point - vertex).norm() < 0.05;
  EXPECT_GE(at_vertex, 1u);

  // With 1 mm noise, different in each frame, most report detections are noise and move.
  test::AddNoise(&ma, 0.001, 1);
  test::AddNoise(&mb, 0.001, 2);
  const std::vector<Landmark> all = DetectLandmarks(ma, o);
  const std::vector<Landmark> stable = DetectStableLandmarks(ma, mb, b_from_a, o);
  size_t kept_vertex = 0;
  for (const Landmark& l : stable) kept_vertex += (l.point - vertex).norm() < 0.05;
  EXPECT_GT(all.size(), 1000u);
  EXPECT_LT(stable.size() * 5, all.size());
  EXPECT_GE(kept_vertex, 1u);
  std::printf("report detector, 1 mm noise: %zu landmarks, %zu stable\n", all.size(), stable.size());
}

TEST(StabilityFilter, UsesTheGivenMotion) {
  Landmark l;
  l.point = {2, 0, 0};
  Landmark moved = l;
  moved.point = {1.9, 0, 0};  // the camera moved 0.1 m forward
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(FilterStableLandmarks({l}, {moved}, T).empty());
  T.translation() = Eigen::Vector3d(-0.1, 0, 0);
  EXPECT_EQ(FilterStableLandmarks({l}, {moved}, T).size(), 1u);
  // A descriptor that does not agree is not the same landmark.
  moved.descriptor[0] = {0, 0, 1};
  EXPECT_TRUE(FilterStableLandmarks({l}, {moved}, T).empty());
  StabilityOptions position_only;
  position_only.max_descriptor_distance = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FilterStableLandmarks({l}, {moved}, T, position_only).size(), 1u);
}

}  // namespace
}  // namespace ceilsim
