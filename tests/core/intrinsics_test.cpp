#include "ceilsim/core/intrinsics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

TEST(IntrinsicsTest, FocalFromHorizontalFov) {
  CameraIntrinsics K;
  K.width = 640;
  K.hfov = 90.0 * 3.14159265358979323846 / 180.0;
  EXPECT_NEAR(K.Focal(), 320.0, 1e-9);
}

TEST(IntrinsicsTest, RayThroughPixelCentres) {
  CameraIntrinsics K;
  K.width = 4;
  K.height = 2;
  const Eigen::Vector3d r = K.Ray(0, 0);  // top-left pixel: left (+y) and up (+z)
  EXPECT_DOUBLE_EQ(r.y(), 1.5);
  EXPECT_DOUBLE_EQ(r.z(), 0.5);
  const Eigen::Vector3d s = K.Ray(3, 1);  // bottom-right: right (-y) and down (-z)
  EXPECT_DOUBLE_EQ(s.y(), -1.5);
  EXPECT_DOUBLE_EQ(s.z(), -0.5);
}

TEST(IntrinsicsTest, DepthIsRangeTimesCosine) {
  CameraIntrinsics K;
  K.width = 8;
  K.height = 6;
  ImageF range(8, 6, 2.0f);
  const ImageF depth = RangeToDepth(K, range);
  for (int row = 0; row < 6; ++row)
    for (int u = 0; u < 8; ++u) {
      const double c = K.Ray(u, row).normalized().x();
      EXPECT_NEAR(depth.at(u, row), 2.0 * c, 1e-6);
    }
  const ImageF back = DepthToRange(K, depth);
  EXPECT_NEAR(back.at(0, 0), 2.0, 1e-6);
}

TEST(IntrinsicsTest, BackProjectSkipsNoData) {
  Measurement m;
  m.intrinsics.width = 2;
  m.intrinsics.height = 1;
  m.range = ImageF(2, 1, 0.0f);
  m.range.at(1, 0) = 3.0f;
  std::vector<int> idx;
  const auto pts = BackProject(m, &idx);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(idx[0], 1);
  EXPECT_NEAR(pts[0].norm(), 3.0, 1e-6);
  EXPECT_LT(pts[0].y(), 0.0);  // the right pixel looks right (-y)
}

TEST(IntrinsicsTest, ValidateNamesTheField) {
  CameraIntrinsics K;
  K.max_range = 0.05;
  try {
    K.Validate("scenario.camera");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_range"), std::string::npos);
  }
  K = CameraIntrinsics{};
  K.width = 0;
  EXPECT_THROW(K.Validate("x"), InputError);
}

}  // namespace
}  // namespace ceilsim
