#include "ceilsim/localization/voxel_downsample.h"

#include <gtest/gtest.h>

#include <limits>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

TEST(VoxelDownsampleTest, KeepsFirstPointPerVoxelInInputOrder) {
  // Voxel 0.1 m: 0.01 and 0.02 share voxel [0, 0.1); 0.11 is in [0.1, 0.2); -0.01 in [-0.1, 0).
  const std::vector<Eigen::Vector3d> in = {
      {0.02, 0, 0}, {0.11, 0, 0}, {0.01, 0, 0}, {-0.01, 0, 0}, {0.19, 0.05, 0.09}};
  const auto out = VoxelDownsample(in, 0.1);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], in[0]);
  EXPECT_EQ(out[1], in[1]);
  EXPECT_EQ(out[2], in[3]);
}

TEST(VoxelDownsampleTest, DropsNonFinitePoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto out = VoxelDownsample({{nan, 0, 0}, {0.5, 0.5, 0.5}}, 0.1);
  ASSERT_EQ(out.size(), 1u);
}

TEST(VoxelDownsampleTest, CentroidsAverageOneVoxel) {
  PointCloud c;
  c.points = {{0.01, 0, 0}, {0.03, 0.02, 0}, {0.11, 0, 0}};
  c.normals = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}};
  const PointCloud out = VoxelDownsampleCentroids(c, 0.1);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_NEAR((out.points[0] - Eigen::Vector3d(0.02, 0.01, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((out.normals[0] - Eigen::Vector3d(0, 1, 1).normalized()).norm(), 0.0, 1e-15);
  EXPECT_EQ(out.points[1], c.points[2]);
}

TEST(VoxelDownsampleTest, RejectsNonPositiveSize) {
  EXPECT_THROW(VoxelDownsample({}, 0.0), InputError);
  EXPECT_THROW(VoxelDownsample({}, -1.0), InputError);
  EXPECT_THROW(VoxelDownsampleCentroids({}, std::numeric_limits<double>::infinity()), InputError);
}

}  // namespace
}  // namespace ceilsim::localization
