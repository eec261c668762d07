// Planar registration, per-point weights, the degeneracy-aware update and surface projection,
// on hand-built planes whose answers are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/target_index.h"

namespace ceilsim::localization {
namespace {

// A wall x = 2 (y in [-1, 1], z in [0, 2]) and a floor z = 0, sampled every `step`.
std::vector<Eigen::Vector3d> WallAndFloor(double step, bool floor = true) {
  std::vector<Eigen::Vector3d> p;
  for (double y = -1.0; y <= 1.0 + 1e-9; y += step) {
    for (double z = 0.0; z <= 2.0 + 1e-9; z += step) p.emplace_back(2.0, y, z);
    if (floor)
      for (double x = 0.5; x <= 2.0 + 1e-9; x += step) p.emplace_back(x, y, 0.0);
  }
  return p;
}

// A second wall y = 1 (x in [0.5, 2]), making x, y and yaw all observable.
std::vector<Eigen::Vector3d> WithSideWall(std::vector<Eigen::Vector3d> p, double step) {
  for (double x = 0.5; x <= 2.0 + 1e-9; x += step)
    for (double z = 0.0; z <= 2.0 + 1e-9; z += step) p.emplace_back(x, 1.0, z);
  return p;
}

std::vector<Eigen::Vector3d> Moved(const std::vector<Eigen::Vector3d>& p,
                                   const Eigen::Isometry3d& T) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& q : p) out.push_back(T * q);
  return out;
}

double PlanarYaw(const Eigen::Isometry3d& T) {
  return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
}

Eigen::Isometry3d Planar(double x, double y, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(Deg2Rad(yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

TEST(PlanarRegistration, HoldsHeightRollAndPitchExactly) {
  const TargetIndex target(WithSideWall(WallAndFloor(0.02), 0.02), {});
  // The source is the scene seen from a pose 4 cm / -3 cm / 2 deg off; the initial guess also
  // carries a 1 cm height and 0.5 deg roll error, which planar registration must not touch.
  const Eigen::Isometry3d T_true = Planar(0.04, -0.03, 2.0);
  const auto source = Moved(WithSideWall(WallAndFloor(0.05), 0.05), T_true.inverse());
  Eigen::Isometry3d init = Eigen::Isometry3d::Identity();
  init.translation().z() = 0.01;
  init.linear() = Eigen::AngleAxisd(Deg2Rad(0.5), Eigen::Vector3d::UnitX()).toRotationMatrix();
  RegistrationOptions o;
  o.planar = true;
  o.convergence.max_iterations = 60;
  const RegistrationResult r = Register(source, target, init, o);
  EXPECT_DOUBLE_EQ(r.pose.translation().z(), 0.01);
  const Eigen::Vector3d up = r.pose.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up0 = init.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(up.z(), up0.z(), 1e-12);  // only yaw about world z changed: the tilt is kept
  EXPECT_GT(std::abs(r.pose.translation().x() - init.translation().x()), 0.02);  // it did move
  EXPECT_EQ(r.information_eigenvalues.size(), 3);
}

TEST(DegeneracyAwareRegistration, OneWallLeavesTheAlongWallDirectionAtTheGuess) {
  // Wall + floor only: y (along the wall) is unobservable. The guess is 5 cm off in x (the
  // wall's normal, observable) and 3 cm off in y. Degeneracy-aware: x is corrected, y stays
  // exactly at the guess; the smallest information eigenvalue is ~0 and counted.
  const TargetIndex target(WallAndFloor(0.02), {});
  const auto source = WallAndFloor(0.05);  // true pose: identity
  RegistrationOptions o;
  o.planar = true;
  o.degeneracy_threshold = 1.0;
  o.convergence.max_iterations = 60;
  const Eigen::Isometry3d init = Planar(0.05, 0.03, 0.0);
  const RegistrationResult r = Register(source, target, init, o);
  EXPECT_NEAR(r.pose.translation().x(), 0.0, 1e-3);
  EXPECT_NEAR(r.pose.translation().y(), 0.03, 2e-5);
  EXPECT_EQ(r.degenerate_directions, 1);
  EXPECT_LT(r.information_eigenvalues(0), 1.0);
  EXPECT_GT(r.information_eigenvalues(1), 100.0);
}

TEST(DegeneracyAwareRegistration, WellConstrainedSceneIsUnaffected) {
  const TargetIndex target(WithSideWall(WallAndFloor(0.02), 0.02), {});
  const Eigen::Isometry3d T_true = Planar(0.03, 0.02, 1.0);
  const auto source = Moved(WithSideWall(WallAndFloor(0.05), 0.05), T_true.inverse());
  RegistrationOptions o;
  o.planar = true;
  o.convergence.max_iterations = 60;
  const RegistrationResult plain = Register(source, target, Eigen::Isometry3d::Identity(), o);
  o.degeneracy_threshold = 1.0;
  const RegistrationResult aware = Register(source, target, Eigen::Isometry3d::Identity(), o);
  EXPECT_EQ(aware.degenerate_directions, 0);
  EXPECT_TRUE(plain.pose.isApprox(aware.pose, 1e-12));
  EXPECT_NEAR(aware.pose.translation().x(), 0.03, 2e-3);
  EXPECT_NEAR(aware.pose.translation().y(), 0.02, 2e-3);
}

TEST(WeightedRegistration, ZeroWeightsSilenceAnOutlierSheet) {
  // The source holds the side-walled scene plus a false sheet 8 cm in front of the wall (a
  // reflection, say). Weighted 0, the sheet cannot pull x; weighted 1, it does.
  const TargetIndex target(WithSideWall(WallAndFloor(0.02), 0.02), {});
  auto source = WithSideWall(WallAndFloor(0.05), 0.05);
  std::vector<double> w(source.size(), 1.0);
  for (double y = -1.0; y <= 1.0; y += 0.025)
    for (double z = 0.3; z <= 1.8; z += 0.025) {
      source.emplace_back(1.94, y, z);
      w.push_back(0.0);
    }
  RegistrationOptions o;
  o.planar = true;
  o.kernel_scale = 1.0;  // no robust kernel: only the weights decide
  const RegistrationResult silenced = Register(source, w, target, Eigen::Isometry3d::Identity(), o);
  EXPECT_NEAR(silenced.pose.translation().x(), 0.0, 1e-3);
  const RegistrationResult plain = Register(source, target, Eigen::Isometry3d::Identity(), o);
  EXPECT_GT(std::abs(plain.pose.translation().x()), 0.005);
}

TEST(WeightedRegistration, RejectsAWrongWeightCountOrANegativeWeight) {
  const TargetIndex target(WallAndFloor(0.05), {});
  const auto source = WallAndFloor(0.1);
  EXPECT_THROW(Register(source, std::vector<double>(3, 1.0), target, Eigen::Isometry3d::Identity(),
                        RegistrationOptions{}),
               std::invalid_argument);
  std::vector<double> w(source.size(), 1.0);
  w[2] = -1.0;
  EXPECT_THROW(Register(source, w, target, Eigen::Isometry3d::Identity(), RegistrationOptions{}),
               std::invalid_argument);
  RegistrationOptions bad;
  bad.degeneracy_threshold = -1.0;
  EXPECT_THROW(bad.Validate(), std::exception);
}

TEST(SurfaceProjection, TwoGridSheetsCollapseOntoTheirMidPlane) {
  // A noisy wall sampled as voxel centroids: two sheets at x = 1.985 and x = 2.015 (a 3 cm
  // voxel boundary through the wall at x = 2). Projected, every point lies within 2 mm of
  // x = 2, and the normals point along x.
  std::vector<Eigen::Vector3d> p;
  for (double y = 0.0; y <= 1.0 + 1e-9; y += 0.03)
    for (double z = 0.0; z <= 1.0 + 1e-9; z += 0.03) {
      p.emplace_back(1.985, y, z);
      p.emplace_back(2.015, y + 0.015, z + 0.015);
    }
  TargetIndexOptions o;
  o.normal_neighbours = 20;
  o.project_to_surface = true;
  const TargetIndex t(p, {}, o);
  int inner = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector3d& q = t.points()[i];
    if (q.y() < 0.1 || q.y() > 0.9 || q.z() < 0.1 || q.z() > 0.9) continue;  // away from borders
    ++inner;
    EXPECT_NEAR(q.x(), 2.0, 2e-3);
    EXPECT_GT(std::abs(t.normals()[i].x()), 0.99);
  }
  EXPECT_GT(inner, 1000);
  // The search structure follows the moved points.
  double d2 = 0.0;
  const int64_t j = t.Nearest(Eigen::Vector3d(2.0, 0.5, 0.5), 0.05, &d2);
  ASSERT_GE(j, 0);
  EXPECT_NEAR(t.points()[size_t(j)].x(), 2.0, 2e-3);
}

TEST(NormalCompatibility, SideWallPointsPairedAcrossTheCornerNoLongerPull) {
  // Two walls meeting at a concave corner (2, 1): x = 2 densely sampled (2 cm) and y = 1
  // sparsely (every 10 cm in x, up to x = 1.9). The source is the true scene plus side-wall
  // points at x = 1.91 .. 1.99 by the corner: their nearest target points lie on the x = 2
  // wall, up to 9 cm away along its normal, and pull the pose along +x... unless the pair's
  // normals (y against x) are compared. With the check every pair left is exact. The sensor
  // is turned 90 deg, so source points and normals are in a frame that differs from the map's.
  std::vector<Eigen::Vector3d> target_points;
  for (double y = -1.0; y <= 1.0 + 1e-9; y += 0.02)
    for (double z = 0.0; z <= 2.0 + 1e-9; z += 0.02) target_points.emplace_back(2.0, y, z);
  for (double x = 0.5; x <= 1.9 + 1e-9; x += 0.1)
    for (double z = 0.0; z <= 2.0 + 1e-9; z += 0.02) target_points.emplace_back(x, 1.0, z);
  const TargetIndex target(target_points, {});
  const Eigen::Isometry3d T_true = Planar(0.0, 0.0, 90.0);
  std::vector<Eigen::Vector3d> world, world_normals;
  for (double y = -1.0; y <= 0.95 + 1e-9; y += 0.05)
    for (double z = 0.1; z <= 1.9 + 1e-9; z += 0.05) {
      world.emplace_back(2.0, y, z);
      world_normals.emplace_back(-1.0, 0.0, 0.0);  // the sign does not matter
    }
  for (double x = 0.5; x <= 1.99 + 1e-9; x += (x < 1.9 - 1e-9 ? 0.1 : 0.02))
    for (double z = 0.1; z <= 1.9 + 1e-9; z += 0.05) {
      world.emplace_back(x, 1.0, z);
      world_normals.emplace_back(0.0, 1.0, 0.0);
    }
  const std::vector<Eigen::Vector3d> source = Moved(world, T_true.inverse());
  std::vector<Eigen::Vector3d> normals;
  for (const auto& n : world_normals) normals.push_back(T_true.linear().transpose() * n);
  const std::vector<double> weights(source.size(), 1.0);
  RegistrationOptions o;
  o.planar = true;
  o.kernel_scale = 1.0;  // no robust kernel: every pair counts fully
  o.convergence.max_correspondence_distance = 0.1;
  o.convergence.max_iterations = 60;
  const RegistrationResult plain = Register(source, weights, normals, target, T_true, o);
  // Pulled along +x (1.2 mm here), towards putting the corner points on the x = 2 wall.
  EXPECT_GT(plain.pose.translation().x(), 0.001);
  o.max_normal_angle = Deg2Rad(30.0);
  const RegistrationResult checked = Register(source, weights, normals, target, T_true, o);
  EXPECT_NEAR(checked.pose.translation().x(), 0.0, 1e-9);
  EXPECT_NEAR(checked.pose.translation().y(), 0.0, 1e-9);
  EXPECT_NEAR(PlanarYaw(checked.pose), Deg2Rad(90.0), 1e-9);
  // Zero normals are unknown, and no normals at all mean no check: as without the check.
  const std::vector<Eigen::Vector3d> unknown(source.size(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(
      Register(source, weights, unknown, target, T_true, o).pose.isApprox(plain.pose, 1e-12));
  EXPECT_TRUE(Register(source, weights, {}, target, T_true, o).pose.isApprox(plain.pose, 1e-12));
  // The wrong count of normals, or an angle out of range.
  EXPECT_THROW(Register(source, weights, std::vector<Eigen::Vector3d>(3), target, T_true, o),
               std::invalid_argument);
  o.max_normal_angle = Deg2Rad(91.0);
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace ceilsim::localization

namespace ceilsim::localization {
namespace {

TEST(MotionPriorRegistration, AFullPriorMatrixWeighsLikeItsDiagonalAndHoldsWhatTheScanCannot) {
  // One wall (x observable, y not): a prior matrix equal to diag(prior_weight) gives the same
  // pose bit for bit; a prior that ties y to the guess (large y-y information) keeps y there
  // while x still goes to the wall (the scan's x information dwarfs the prior's).
  const TargetIndex target(WallAndFloor(0.02), {});
  const auto source = WallAndFloor(0.05);  // true pose: identity
  RegistrationOptions o;
  o.planar = true;
  o.convergence.max_iterations = 60;
  o.prior_weight << 1, 2, 0, 0, 0, 3;
  const Eigen::Isometry3d init = Planar(0.05, 0.03, 0.5);
  const RegistrationResult diag = Register(source, target, init, o);
  RegistrationOptions m = o;
  m.prior_weight.setZero();
  m.prior_information = o.prior_weight.asDiagonal();
  const RegistrationResult full = Register(source, target, init, m);
  EXPECT_TRUE(full.pose.isApprox(diag.pose, 1e-15));
  m.prior_information.setZero();
  m.prior_information(1, 1) = 1e9;
  m.prior_information(5, 5) = 1.0;
  const RegistrationResult held = Register(source, target, init, m);
  EXPECT_NEAR(held.pose.translation().x(), 0.0, 1e-3);
  // Held in the prior's coordinates, where the translation is dR (t - t0) (rotations about the
  // sensor): undoing the 0.5 deg turns the 5 cm x correction by 0.5 deg, so in the world y
  // moves by -sin(0.5 deg) x 0.05 m = -0.436 mm.
  EXPECT_NEAR(held.pose.translation().y(), 0.03 - std::sin(Deg2Rad(0.5)) * 0.05, 2e-5);
  // The data information is returned: the wall informs x (normal +x), not y.
  EXPECT_GT(held.information(0, 0), 100.0);
  EXPECT_NEAR(held.information(1, 1), 0.0, 1e-6);
  // Asymmetric or negative priors are refused.
  m.prior_information(0, 1) = 5.0;
  EXPECT_THROW(Register(source, target, init, m), InputError);
  m.prior_information.setZero();
  m.prior_information(0, 0) = -1.0;
  EXPECT_THROW(Register(source, target, init, m), InputError);
}

}  // namespace
}  // namespace ceilsim::localization
