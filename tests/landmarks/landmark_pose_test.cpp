#include "ceilsim/landmarks/landmark_pose.h"

#include <gtest/gtest.h>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/core/random.h"

namespace ceilsim {
namespace {

Eigen::Isometry3d KnownMotion() {
  Pose p;
  p.position = {0.5, -0.2, 0.1};
  p.yaw = Deg2Rad(20);
  p.pitch = Deg2Rad(5);
  p.roll = Deg2Rad(-3);
  return p.ToIsometry();
}

// 100 matches in a 10 m cube: the first 70 exact, the last 30 with random targets.
std::vector<LandmarkMatch> Matches(uint64_t seed) {
  Rng rng(seed);
  const Eigen::Isometry3d T = KnownMotion();
  std::vector<LandmarkMatch> m(100);
  for (int i = 0; i < 100; ++i) {
    m[size_t(i)].source = 10.0 * Eigen::Vector3d(rng.Uniform(), rng.Uniform(), rng.Uniform());
    m[size_t(i)].target = i < 70 ? Eigen::Vector3d(T * m[size_t(i)].source)
                                 : Eigen::Vector3d(10.0 * Eigen::Vector3d(rng.Uniform(), rng.Uniform(), rng.Uniform()));
  }
  return m;
}

TEST(LandmarkPose, RansacRecoversTheMotionWithThirtyPercentOutliers) {
  const LandmarkPoseResult r = EstimatePoseFromLandmarks(Matches(5));
  ASSERT_TRUE(r.ok);
  EXPECT_LT((r.transform.matrix() - KnownMotion().matrix()).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_EQ(r.inliers.size(), 70u);
  for (int i = 0; i < 70; ++i) EXPECT_EQ(r.inliers[size_t(i)], i);
  EXPECT_LT(r.rmse, 1e-9);
}

TEST(LandmarkPose, SeededAndDeterministic) {
  const std::vector<LandmarkMatch> m = Matches(9);
  LandmarkPoseOptions o;
  o.seed = 42;
  const LandmarkPoseResult a = EstimatePoseFromLandmarks(m, o), b = EstimatePoseFromLandmarks(m, o);
  EXPECT_EQ(a.transform.matrix(), b.transform.matrix());  // bit for bit
  EXPECT_EQ(a.inliers, b.inliers);
  o.seed = 43;
  const LandmarkPoseResult c = EstimatePoseFromLandmarks(m, o);
  EXPECT_LT((c.transform.matrix() - a.transform.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LandmarkPose, FitRigidIsExactOnThreePoints) {
  const Eigen::Isometry3d T = KnownMotion();
  const std::vector<Eigen::Vector3d> s = {{1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  std::vector<Eigen::Vector3d> t;
  for (const auto& p : s) t.push_back(T * p);
  EXPECT_LT((FitRigid(s, t).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LandmarkPose, FailsVisiblyOnTooFewOrCollinearMatches) {
  std::vector<LandmarkMatch> m = Matches(1);
  m.resize(2);
  EXPECT_FALSE(EstimatePoseFromLandmarks(m).ok);
  std::vector<LandmarkMatch> line(10);
  for (int i = 0; i < 10; ++i) line[size_t(i)].source = line[size_t(i)].target = {double(i), 0, 0};
  EXPECT_FALSE(EstimatePoseFromLandmarks(line).ok);
  LandmarkPoseOptions o;
  o.min_inliers = 2;
  EXPECT_THROW(o.Validate("test"), InputError);
}

}  // namespace
}  // namespace ceilsim
