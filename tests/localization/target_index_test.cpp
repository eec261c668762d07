#include "ceilsim/localization/target_index.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

// A 1 m square of the plane z = 1 sampled every 0.1 m (11 x 11 points).
std::vector<Eigen::Vector3d> Plane() {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) p.emplace_back(0.1 * i, 0.1 * j, 1.0);
  return p;
}

TEST(TargetIndexTest, NearestRespectsTheRadius) {
  const TargetIndex index(Plane(), {});
  double d2 = -1;
  // Query 0.3 m above grid point (0.5, 0.5, 1): that point is the nearest, at 0.3 m.
  const int64_t j = index.Nearest({0.5, 0.5, 1.3}, 0.31, &d2);
  ASSERT_GE(j, 0);
  EXPECT_NEAR((index.points()[size_t(j)] - Eigen::Vector3d(0.5, 0.5, 1.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(d2, 0.09, 1e-12);
  EXPECT_EQ(index.Nearest({0.5, 0.5, 1.3}, 0.29, &d2), -1);
}

TEST(TargetIndexTest, PcaNormalsOfAPlanePointAlongZ) {
  const TargetIndex index(Plane(), {});
  ASSERT_TRUE(index.has_normals());
  for (const Eigen::Vector3d& n : index.normals()) EXPECT_NEAR(std::abs(n.z()), 1.0, 1e-12);
}

TEST(TargetIndexTest, NormalsAreNotComputedWhenDisabledOrGiven) {
  TargetIndexOptions o;
  o.compute_normals = false;
  EXPECT_FALSE(TargetIndex(Plane(), {}, o).has_normals());
  const std::vector<Eigen::Vector3d> given(121, Eigen::Vector3d::UnitX());
  EXPECT_EQ(TargetIndex(Plane(), given).normals()[7], Eigen::Vector3d::UnitX());
  EXPECT_THROW(TargetIndex(Plane(), std::vector<Eigen::Vector3d>(3)), InputError);
}

TEST(TargetIndexTest, AddGrowsTheMapAndItsNormals) {
  std::vector<Eigen::Vector3d> a = Plane(), b;
  for (const Eigen::Vector3d& p : a) b.emplace_back(p.x() + 2.0, p.y(), 1.0);  // a second patch
  TargetIndex index(a, {});
  double d2 = 0;
  EXPECT_EQ(index.Nearest({2.5, 0.5, 1.0}, 0.5, &d2), -1);
  index.Add(b);
  ASSERT_EQ(index.size(), 242u);
  ASSERT_EQ(index.normals().size(), 242u);
  const int64_t j = index.Nearest({2.5, 0.5, 1.05}, 0.5, &d2);
  ASSERT_GE(j, 121);
  EXPECT_NEAR(d2, 0.05 * 0.05, 1e-12);
  EXPECT_NEAR(std::abs(index.normals()[size_t(j)].z()), 1.0, 1e-12);
}

TEST(TargetIndexTest, PcaNormalNeedsThreePoints) {
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(PcaNormal(p, {0, 1}), Eigen::Vector3d::Zero());
}

TEST(TargetIndexTest, OptionsAreValidated) {
  TargetIndexOptions o;
  o.leaf_size = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.normal_neighbours = 2;
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace ceilsim::localization
