#include "ceilsim/landmarks/landmark_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "ceilsim/landmarks/landmark_detector.h"
#include "ceilsim/landmarks/landmark_pose.h"
#include "synthetic_scene.h"

namespace ceilsim {
namespace {

// A 6 x 4 m room with a 1 x 1 m block standing out of its north wall: concave corners at
// (6,4), (4,4), (3,4) and convex ones at (4,3), (3,3); the camera looks north-east at them.
const std::vector<Eigen::Vector2d> kRoom = {{0, 0}, {6, 0}, {6, 4}, {4, 4},
                                            {4, 3}, {3, 3}, {3, 4}, {0, 4}};

Pose CameraAt(int frame) {
  Pose p;
  p.yaw = Deg2Rad(47.0 + 2.0 * frame);
  p.position = Eigen::Vector3d(1.0, 0.8, 1.2) + 0.1 * frame * Eigen::Vector3d(std::cos(p.yaw), std::sin(p.yaw), 0);
  return p;
}

// Index of the room vertex nearest to a body-frame point, and its horizontal distance.
std::pair<int, double> NearestVertex(const Pose& pose, const Eigen::Vector3d& body) {
  const Eigen::Vector3d w = pose.ToIsometry() * body;
  int best = -1;
  double d = 1e9;
  for (int i = 0; i < int(kRoom.size()); ++i)
    if (test::DistanceToVertical(w, kRoom[size_t(i)]) < d) {
      d = test::DistanceToVertical(w, kRoom[size_t(i)]);
      best = i;
    }
  return {best, d};
}

std::vector<Landmark> Detect(int frame) {
  return DetectLandmarks(test::Render(CameraIntrinsics{}, CameraAt(frame),
                                      test::PolygonRoom(kRoom, 0.0, 2.5)),
                         {});
}

Eigen::Isometry3d TrueMotion(int from, int to) {
  return CameraAt(to).ToIsometry().inverse() * CameraAt(from).ToIsometry();
}

// The odometry guess: the true motion off by 3 cm and 1 degree.
Eigen::Isometry3d Predicted(int from, int to) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.translation() = Eigen::Vector3d(0.03, -0.01, 0.0);
  e.linear() = Eigen::AngleAxisd(Deg2Rad(1.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return e * TrueMotion(from, to);
}

TEST(LandmarkTracking, DetectionsSitOnTheRoomCorners) {
  const std::vector<Landmark> ls = Detect(0);
  std::map<int, int> per_vertex;
  for (const Landmark& l : ls) {
    const auto [v, d] = NearestVertex(CameraAt(0), l.point);
    EXPECT_LT(d, 0.02) << "vertex " << v;
    ++per_vertex[v];
  }
  EXPECT_GE(per_vertex.size(), 3u);  // (6,4), (4,3), (3,3), (3,4) are in view
}

TEST(LandmarkTracking, AssociatesTheSameCornersAfterASmallMotion) {
  const std::vector<Landmark> a = Detect(0), b = Detect(1);
  const std::vector<LandmarkMatch> m = AssociateLandmarks(a, b, Predicted(0, 1), {});
  ASSERT_GE(m.size(), 10u);
  for (const LandmarkMatch& x : m) {
    EXPECT_EQ(NearestVertex(CameraAt(0), x.source).first, NearestVertex(CameraAt(1), x.target).first);
    // Same height band, so the same world point.
    EXPECT_LT((CameraAt(0).ToIsometry() * x.source - CameraAt(1).ToIsometry() * x.target).norm(), 0.02);
  }
  // The landmark fit corrects the odometry guess.
  const LandmarkPoseResult fit = EstimatePoseFromLandmarks(m);
  ASSERT_TRUE(fit.ok);
  const Eigen::Isometry3d err = fit.transform.inverse() * TrueMotion(0, 1);
  EXPECT_LT(err.translation().norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(err.linear()).angle(), Deg2Rad(0.2));
}

TEST(LandmarkTracking, TrackerKeepsIdsAcrossFrames) {
  LandmarkTracker tracker;
  std::map<int, std::pair<int, long>> corner_of_id;  // id -> (vertex, height band)
  size_t repeated = 0;
  for (int frame = 0; frame < 4; ++frame) {
    const std::vector<Landmark> ls = Detect(frame);
    const std::vector<int> ids =
        tracker.Update(ls, frame == 0 ? Eigen::Isometry3d::Identity() : Predicted(frame - 1, frame));
    ASSERT_EQ(ids.size(), ls.size());
    int matched_before = 0;
    for (size_t j = 0; j < ls.size(); ++j) {
      matched_before += corner_of_id.count(ids[j]) ? 1 : 0;
      const std::pair<int, long> key{NearestVertex(CameraAt(frame), ls[j].point).first,
                                     std::lround((CameraAt(frame).ToIsometry() * ls[j].point).z() / 0.25)};
      auto [it, fresh] = corner_of_id.emplace(ids[j], key);
      if (!fresh) {
        EXPECT_EQ(it->second, key) << "id " << ids[j] << " jumped corners in frame " << frame;
        ++repeated;
      }
    }
    if (frame > 0) {
      EXPECT_EQ(tracker.LastMatches().size(), size_t(matched_before));
    }
  }
  EXPECT_GE(repeated, 20u);
  size_t confirmed = 0;
  for (const Track& t : tracker.Tracks()) confirmed += t.Confirmed(TrackerOptions{});
  EXPECT_GE(confirmed, 10u);
}

}  // namespace
}  // namespace ceilsim
