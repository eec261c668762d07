#include "ceilsim/localization/registration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/registration_guard.h"
#include "ceilsim/localization/se3.h"
#include "synthetic_scene.h"

namespace ceilsim::localization {
namespace {

// A known 6-DoF pose: 8 cm / 5 cm / 3 cm and 4 deg about a skew axis.
Eigen::Isometry3d KnownPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(Deg2Rad(4.0), Eigen::Vector3d(0.3, -0.5, 0.8).normalized())
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.08, -0.05, 0.03);
  return T;
}

class RegistrationTest : public ::testing::TestWithParam<IcpMethod> {};

TEST_P(RegistrationTest, RecoversAKnownPoseOnASyntheticCorner) {
  // Target: the scene sampled every 2 cm, PCA normals. Source: the scene sampled every 5 cm
  // (other points than the target's: no exact pairs), seen from the known pose.
  const test::SyntheticScene map = test::MakeCornerScene(0.02);
  const TargetIndex index(map.points, {});
  const Eigen::Isometry3d T_true = KnownPose();
  const auto source = test::InFrame(test::MakeCornerScene(0.05).points, T_true);
  RegistrationOptions opt;
  opt.method = GetParam();
  opt.convergence.max_iterations = 100;
  const RegistrationResult r = Register(source, index, Eigen::Isometry3d::Identity(), opt);
  const PoseError e = ComparePoses(r.pose, T_true);
  EXPECT_LT(e.translation, 1e-3) << IcpMethodName(GetParam());
  EXPECT_LT(e.rotation, Deg2Rad(0.05)) << IcpMethodName(GetParam());
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.fitness, 1.0);
  // Every 5 cm point lies on a face sampled every 2 cm: the nearest sample is at most
  // half a grid diagonal away (sqrt(2) * 1 cm), and the RMS well under it.
  EXPECT_LT(r.inlier_rmse, 0.0142);
  EXPECT_GT(r.iterations, 1);
}

TEST_P(RegistrationTest, SameBytesForOneTwoAndThreeThreads) {
  const test::SyntheticScene map = test::MakeCornerScene(0.03);
  const TargetIndex index(map.points, {});
  const auto source = test::InFrame(test::MakeCornerScene(0.07).points, KnownPose());
  RegistrationOptions opt;
  opt.method = GetParam();
  opt.threads = 1;
  const RegistrationResult a = Register(source, index, Eigen::Isometry3d::Identity(), opt);
  for (int threads : {2, 3}) {
    opt.threads = threads;
    const RegistrationResult b = Register(source, index, Eigen::Isometry3d::Identity(), opt);
    EXPECT_EQ(std::memcmp(a.pose.matrix().data(), b.pose.matrix().data(), 16 * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.fitness, &b.fitness, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.inlier_rmse, &b.inlier_rmse, sizeof(double)), 0);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, RegistrationTest,
                         ::testing::Values(IcpMethod::kPointToPlane, IcpMethod::kPointToPoint));

TEST(RegistrationTest, ConvergedPairsAsFinalSkipsOnlyTheLastPass) {
  // The corner from a known pose: with converged_pairs_as_final the same pose, steps and
  // convergence (the flag changes only what is reported), the same inlier count, and an inlier
  // RMSE from the last iteration's pairs, taken before a final step below 1e-5 m: within
  // 1e-5 m of the final pass's (|d(p) - d(p')| <= |p - p'| per pair). Without convergence the
  // final pass runs either way: the same bytes.
  const test::SyntheticScene map = test::MakeCornerScene(0.02);
  const TargetIndex index(map.points, {});
  const auto source = test::InFrame(test::MakeCornerScene(0.05).points, KnownPose());
  RegistrationOptions opt;
  opt.convergence.max_iterations = 100;
  const RegistrationResult a = Register(source, index, Eigen::Isometry3d::Identity(), opt);
  opt.converged_pairs_as_final = true;
  const RegistrationResult b = Register(source, index, Eigen::Isometry3d::Identity(), opt);
  ASSERT_TRUE(a.converged);
  EXPECT_TRUE(b.converged);
  EXPECT_TRUE(a.pose.matrix() == b.pose.matrix());
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_NEAR(a.inlier_rmse, b.inlier_rmse, 1e-5);
  opt.convergence.max_iterations = 2;  // stopped before converging
  const RegistrationResult c = Register(source, index, Eigen::Isometry3d::Identity(), opt);
  opt.converged_pairs_as_final = false;
  const RegistrationResult d = Register(source, index, Eigen::Isometry3d::Identity(), opt);
  EXPECT_FALSE(c.converged);
  EXPECT_TRUE(c.pose.matrix() == d.pose.matrix());
  EXPECT_EQ(c.inlier_rmse, d.inlier_rmse);
  EXPECT_EQ(c.fitness, d.fitness);
}

TEST(RegistrationGuardTest, RefusesAnUnrelatedCloudAndAcceptsTheRightOne) {
  const test::SyntheticScene map = test::MakeCornerScene(0.03);
  const TargetIndex index(map.points, {});
  // Unrelated: a 1 m sphere floating at (1.5, 1.5, 1.2): nothing like the corner.
  std::vector<Eigen::Vector3d> sphere;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 80; ++j) {
      const double th = kPi * (i + 0.5) / 40, ph = 2 * kPi * j / 80;
      sphere.emplace_back(1.5 + std::sin(th) * std::cos(ph), 1.5 + std::sin(th) * std::sin(ph),
                          1.2 + std::cos(th));
    }
  const RegistrationResult bad = Register(sphere, index, Eigen::Isometry3d::Identity());
  const GuardVerdict v = CheckRegistration(bad);
  EXPECT_FALSE(v.accepted) << "fitness " << bad.fitness << " rmse " << bad.inlier_rmse;
  EXPECT_FALSE(v.reason.empty());
  EXPECT_TRUE(RegistrationCollapsed(bad));

  const auto source = test::InFrame(test::MakeCornerScene(0.07).points, KnownPose());
  const RegistrationResult good = Register(source, index, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(CheckRegistration(good).accepted) << CheckRegistration(good).reason;
}

TEST(RegistrationGuardTest, ThresholdsAreTheBoundaries) {
  RegistrationResult r;
  r.fitness = 0.5;
  r.inlier_rmse = 0.05;
  EXPECT_TRUE(CheckRegistration(r).accepted);  // defaults 0.5 and 0.05 m are inclusive
  r.fitness = 0.4999;
  EXPECT_EQ(CheckRegistration(r).reason, "fitness 0.500 < 0.500");
  r.fitness = 0.9;
  r.inlier_rmse = 0.0501;
  EXPECT_FALSE(CheckRegistration(r).accepted);
  r.inlier_rmse = 0.01;
  RegistrationGuardOptions o;
  o.require_convergence = true;
  EXPECT_FALSE(CheckRegistration(r, o).accepted);
  r.converged = true;
  EXPECT_TRUE(CheckRegistration(r, o).accepted);
  o.min_fitness = 1.5;
  EXPECT_THROW(CheckRegistration(r, o), InputError);
}

TEST(RegistrationGuardTest, NoiseAwareLimitWidensByTheScansSigma) {
  // sigmas 1 and 2 cm: RMS sqrt((1 + 4) / 2) cm = 1.5811 cm; 3 of them 4.7434 cm; with 5 cm:
  // sqrt(25 + 22.5) cm = 6.8920 cm.
  EXPECT_NEAR(NoiseAwareRmseLimit(0.05, 3.0, {0.01, 0.02}), std::sqrt(0.00475), 1e-12);
  EXPECT_DOUBLE_EQ(NoiseAwareRmseLimit(0.05, 0.0, {0.01, 0.02}), 0.05);
  EXPECT_DOUBLE_EQ(NoiseAwareRmseLimit(0.05, 3.0, {}), 0.05);
  EXPECT_THROW(NoiseAwareRmseLimit(0.05, 3.0, {0.01, -0.01}), std::invalid_argument);
  EXPECT_THROW(NoiseAwareRmseLimit(0.05, -1.0, {0.01}), std::invalid_argument);
}

TEST(RegistrationTest, EvaluateCountsInliersWithinTheRadius) {
  // Target: points (0,0,0) and (1,0,0). Source: 0.1 m and 0.3 m from them, and one 2 m away.
  const TargetIndex index({{0, 0, 0}, {1, 0, 0}}, {}, [] {
    TargetIndexOptions o;
    o.compute_normals = false;
    return o;
  }());
  const RegistrationResult r = EvaluateRegistration({{0, 0.1, 0}, {1, 0, 0.3}, {0, 0, 2}}, index,
                                                    Eigen::Isometry3d::Identity(), 0.5, 1);
  EXPECT_EQ(r.inliers, 2u);
  EXPECT_NEAR(r.fitness, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(r.inlier_rmse, std::sqrt((0.01 + 0.09) / 2), 1e-15);
}

TEST(RegistrationTest, PointToPlaneWithoutNormalsIsAProgrammingError) {
  TargetIndexOptions o;
  o.compute_normals = false;
  const TargetIndex index(test::MakeCornerScene(0.1).points, {}, o);
  EXPECT_THROW(Register({{0, 0, 0}}, index, Eigen::Isometry3d::Identity()), std::logic_error);
}

TEST(RegistrationTest, OptionsAreValidatedAndMethodsParsed) {
  RegistrationOptions o;
  o.threads = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.convergence.max_correspondence_distance = 0;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_EQ(ParseIcpMethod("point2point", "--method"), IcpMethod::kPointToPoint);
  EXPECT_THROW(ParseIcpMethod("gicp", "--method"), InputError);
}

}  // namespace
}  // namespace ceilsim::localization
