#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/core/random.h"
#include "ceilsim/eval/association.h"
#include "ceilsim/eval/trajectory_error.h"
#include "ceilsim/eval/umeyama.h"

namespace ceilsim::eval {
namespace {

Eigen::Isometry3d MakePose(const Eigen::Vector3d& t, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

// A wiggly 3-D trajectory, 0.1 s apart, so alignments are well determined.
std::vector<StampedPose> Wiggle(int n) {
  std::vector<StampedPose> out;
  for (int k = 0; k < n; ++k) {
    const double s = 0.1 * k;
    StampedPose p;
    p.timestamp = 100.0 + 0.1 * k;
    p.pose = MakePose({s, std::sin(s), 0.3 * std::cos(0.7 * s)},
                      Eigen::AngleAxisd(0.2 * s, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix());
    out.push_back(p);
  }
  return out;
}

TEST(Umeyama, RecoversSimilarity) {
  Rng rng(7);
  std::vector<Eigen::Vector3d> src, dst;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.4, -3.0, 2.2);
  const double s = 1.7;
  for (int i = 0; i < 50; ++i) {
    src.emplace_back(rng.Normal(), rng.Normal(), rng.Normal());
    dst.push_back(s * R * src.back() + t);
  }
  const Eigen::Matrix4d T = Umeyama(src, dst, true);
  EXPECT_NEAR((T.topLeftCorner<3, 3>() - s * R).norm(), 0.0, 1e-9);
  EXPECT_NEAR((T.topRightCorner<3, 1>() - t).norm(), 0.0, 1e-9);
  EXPECT_NEAR(T(3, 3), 1.0, 0.0);
  // Without scale: the best rigid fit keeps R exactly (the points are a scaled copy).
  const Eigen::Matrix4d E = Umeyama(src, dst, false);
  EXPECT_NEAR((E.topLeftCorner<3, 3>() - R).norm(), 0.0, 1e-9);
}

TEST(Umeyama, RecoversSe3AndRejectsReflection) {
  Rng rng(3);
  std::vector<Eigen::Vector3d> src, dst;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-2.5, Eigen::Vector3d(0.1, 0.9, 0.3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(-1, 2, 3);
  for (int i = 0; i < 20; ++i) {
    src.emplace_back(rng.Normal(), rng.Normal(), rng.Normal());
    dst.push_back(R * src.back() + t);
  }
  const Eigen::Matrix4d T = Umeyama(src, dst, false);
  EXPECT_NEAR((T.topLeftCorner<3, 3>() - R).norm(), 0.0, 1e-9);
  EXPECT_NEAR((T.topRightCorner<3, 1>() - t).norm(), 0.0, 1e-9);
  // A mirrored copy: the result must still be a rotation (det +1), not the reflection.
  for (auto& p : dst) p.x() = -p.x();
  const Eigen::Matrix4d M = Umeyama(src, dst, false);
  const double det = M.topLeftCorner<3, 3>().determinant();
  EXPECT_NEAR(det, 1.0, 1e-9);
}

TEST(Association, GreedyByTimeDifference) {
  std::vector<StampedPose> a(2), b(1);
  a[0].timestamp = 0.0;
  a[1].timestamp = 0.01;
  b[0].timestamp = 0.009;
  const auto m = Associate(a, b);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], std::make_pair(size_t(1), size_t(0)));
}

TEST(Association, JitterMissingAndOffset) {
  auto truth = Wiggle(50);
  std::vector<StampedPose> est;
  Rng rng(11);
  for (size_t k = 0; k < truth.size(); ++k) {
    if (k % 5 == 4) continue;  // 10 frames missing in the estimate
    StampedPose p = truth[k];
    p.timestamp += 0.009 * (2.0 * rng.Uniform() - 1.0);  // |jitter| < 0.009 s < 0.02 s
    est.push_back(p);
  }
  const auto m = Associate(truth, est);
  ASSERT_EQ(m.size(), 40u);
  for (const auto& [i, j] : m) EXPECT_NEAR(truth[i].timestamp, est[j].timestamp, 0.009);
  const AteResult ate = ComputeAte(truth, est, Alignment::kNone);
  EXPECT_EQ(ate.associated, 40u);
  EXPECT_NEAR(ate.translation.max, 0.0, 1e-12);
  // Shifted by 0.05 s: nothing within 0.02 s, unless the offset undoes it.
  for (auto& p : est) p.timestamp += 0.05;
  EXPECT_TRUE(Associate(truth, est).empty());
  EXPECT_THROW(ComputeAte(truth, est, Alignment::kSe3), InputError);
  AssociationOptions o;
  o.offset = -0.05;
  EXPECT_EQ(Associate(truth, est, o).size(), 40u);
}

TEST(Ate, IdenticalIsZero) {
  const auto t = Wiggle(40);
  for (Alignment a : {Alignment::kNone, Alignment::kSe3, Alignment::kSim3}) {
    const AteResult r = ComputeAte(t, t, a);
    EXPECT_EQ(r.associated, 40u);
    EXPECT_NEAR(r.translation.rmse, 0.0, 1e-9);
    EXPECT_NEAR(r.translation.max, 0.0, 1e-9);
  }
}

TEST(Ate, ShiftedCopy) {
  const auto truth = Wiggle(40);
  auto est = truth;
  const Eigen::Vector3d shift(0.3, -0.2, 0.1);
  for (auto& p : est) p.pose.translation() += shift;
  const AteResult none = ComputeAte(truth, est, Alignment::kNone);
  EXPECT_NEAR(none.translation.rmse, shift.norm(), 1e-12);
  EXPECT_NEAR(none.translation.mean, shift.norm(), 1e-12);
  EXPECT_NEAR(none.translation.median, shift.norm(), 1e-12);
  EXPECT_NEAR(none.translation.max, shift.norm(), 1e-12);
  const AteResult se3 = ComputeAte(truth, est, Alignment::kSe3);
  EXPECT_NEAR(se3.translation.max, 0.0, 1e-9);
  EXPECT_NEAR((se3.alignment.topRightCorner<3, 1>() + shift).norm(), 0.0, 1e-9);
}

TEST(Ate, Sim3RemovesScale) {
  const auto truth = Wiggle(40);
  auto est = truth;
  for (auto& p : est) p.pose.translation() *= 0.5;
  const AteResult se3 = ComputeAte(truth, est, Alignment::kSe3);
  EXPECT_GT(se3.translation.rmse, 0.1);
  const AteResult sim3 = ComputeAte(truth, est, Alignment::kSim3);
  EXPECT_NEAR(sim3.translation.max, 0.0, 1e-9);
  EXPECT_NEAR(sim3.scale, 2.0, 1e-9);
}

TEST(Ate, MedianOfKnownErrors) {
  // Errors 0.1, 0.2, 0.3, 0.4 (unaligned): rmse sqrt(0.3/4), mean 0.25, median 0.25, max 0.4.
  std::vector<StampedPose> truth(4), est(4);
  for (int k = 0; k < 4; ++k) {
    truth[k].timestamp = est[k].timestamp = k;
    truth[k].pose.translation() = Eigen::Vector3d(k, 0, 0);
    est[k].pose.translation() = Eigen::Vector3d(k, 0.1 * (k + 1), 0);
  }
  const AteResult r = ComputeAte(truth, est, Alignment::kNone);
  EXPECT_NEAR(r.translation.rmse, std::sqrt(0.3 / 4.0), 1e-12);
  EXPECT_NEAR(r.translation.mean, 0.25, 1e-12);
  EXPECT_NEAR(r.translation.median, 0.25, 1e-12);
  EXPECT_NEAR(r.translation.max, 0.4, 1e-12);
  EXPECT_NEAR(r.translation.min, 0.1, 1e-12);
}

// Straight line along world x, 0.1 m steps, camera looking along +x (optical z = world x).
std::vector<StampedPose> Line(int n) {
  std::vector<StampedPose> out;
  for (int k = 0; k < n; ++k) {
    StampedPose p;
    p.timestamp = 0.1 * k;
    p.pose = MakePose({0.1 * k, 1.0, 0.5}, OpticalToBody());
    out.push_back(p);
  }
  return out;
}

TEST(Rpe, ConstantScaleDriftPerMetre) {
  const auto truth = Line(101);  // 10 m
  auto est = truth;
  for (auto& p : est) p.pose.translation().x() *= 1.02;  // 2 cm of error per metre travelled
  RpeOptions o;
  o.delta = 1.0;
  const RpeResult r = ComputeRpe(truth, est, o);
  EXPECT_GE(r.pairs, 8u);
  EXPECT_NEAR(r.translation_per_metre, 0.02, 1e-9);
  EXPECT_NEAR(r.rotation_per_metre, 0.0, 1e-9);
  EXPECT_NEAR(r.rotation.max, 0.0, 1e-9);
  o.all_pairs = true;
  o.rel_tol = 0.05;  // (i = 91 would pair with 100 over 0.9 m at rel_tol 0.1, as in evo)
  const RpeResult all = ComputeRpe(truth, est, o);
  EXPECT_EQ(all.pairs, 91u);  // i = 0..90 each pairs with i + 10
  EXPECT_NEAR(all.translation_per_metre, 0.02, 1e-9);
  EXPECT_NEAR(all.translation.mean, 0.02, 1e-9);  // every pair spans 1 m
  // Sim(3) alignment removes a pure scale error.
  o.align = Alignment::kSim3;
  EXPECT_NEAR(ComputeRpe(truth, est, o).translation_per_metre, 0.0, 1e-9);
}

TEST(Rpe, ConstantHeadingDriftPerMetre) {
  const auto truth = Line(101);
  auto est = truth;
  const double k = Deg2Rad(0.5);  // 0.5 degrees per metre, about the optical (travel) axis
  for (auto& p : est)
    p.pose.linear() = p.pose.linear() * Eigen::AngleAxisd(k * p.pose.translation().x(), Eigen::Vector3d::UnitZ());
  RpeOptions o;
  o.all_pairs = true;
  o.rel_tol = 0.05;
  const RpeResult r = ComputeRpe(truth, est, o);
  EXPECT_NEAR(r.rotation_per_metre, 0.5, 1e-9);
  EXPECT_NEAR(r.rotation.mean, 0.5, 1e-9);
  EXPECT_NEAR(r.translation_per_metre, 0.0, 1e-9);
}

TEST(Rpe, BadInput) {
  const auto truth = Line(5);  // 0.4 m long
  RpeOptions o;
  EXPECT_THROW(ComputeRpe(truth, truth, o), InputError);  // no pair spans 1 m
  o.delta = -1;
  EXPECT_THROW(ComputeRpe(truth, truth, o), InputError);
  EXPECT_THROW(ParseAlignment("umeyama", "--align"), InputError);
  EXPECT_EQ(ParseAlignment("sim3", "--align"), Alignment::kSim3);
}

}  // namespace
}  // namespace ceilsim::eval
