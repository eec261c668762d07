#include "ceilsim/core/intrinsics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "ceilsim/core/error.h"
#include "ceilsim/core/unit_ray_table.h"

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

TEST(IntrinsicsTest, UnitRayTableHoldsExactlyTheUnitRays) {
  // 2 x 1 pixels, 90 deg: f = 1 / tan(45 deg) = 1, so the left pixel looks along (1, 0.5, 0)
  // and the right one along (1, -0.5, 0), each divided by sqrt(1.25).
  CameraIntrinsics K;
  K.width = 2;
  K.height = 1;
  K.hfov = 3.14159265358979323846 / 2.0;
  UnitRayTable table;
  const std::vector<Eigen::Vector3d>& small = table.Rays(K);
  ASSERT_EQ(small.size(), 2u);
  EXPECT_NEAR(small[0].x(), 1.0 / std::sqrt(1.25), 1e-15);
  EXPECT_NEAR(small[0].y(), 0.5 / std::sqrt(1.25), 1e-15);
  EXPECT_EQ(small[0].z(), 0.0);
  EXPECT_NEAR(small[1].y(), -0.5 / std::sqrt(1.25), 1e-15);
  // Bit for bit the vectors UnitRay gives, at several sizes and fields of view (the table
  // follows a change of any of them).
  for (const auto& [w, h, deg] : {std::tuple{320, 240, 60.0}, std::tuple{7, 3, 100.0},
                                  std::tuple{7, 3, 35.0}, std::tuple{64, 48, 35.0}}) {
    K.width = w;
    K.height = h;
    K.hfov = deg * 3.14159265358979323846 / 180.0;
    const std::vector<Eigen::Vector3d>& rays = table.Rays(K);
    ASSERT_EQ(rays.size(), size_t(w) * size_t(h));
    for (int row = 0; row < h; ++row)
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector3d a = rays[size_t(row) * size_t(w) + size_t(u)], b = K.UnitRay(u, row);
        ASSERT_TRUE(a.x() == b.x() && a.y() == b.y() && a.z() == b.z())
            << w << "x" << h << " " << deg;
      }
  }
}

TEST(IntrinsicsTest, BackProjectWithTheTableGivesTheSamePoints) {
  Measurement m;
  m.intrinsics.width = 40;
  m.intrinsics.height = 30;
  m.range = ImageF(40, 30, 0.0f);
  for (int row = 0; row < 30; ++row)
    for (int u = 0; u < 40; ++u)
      if ((u * 7 + row * 3) % 5 != 0) m.range.at(u, row) = 0.5f + 0.01f * float(u + row);
  UnitRayTable table;
  std::vector<int> idx;
  const auto fast = BackProject(m, table, &idx);
  // The reference: every valid pixel times UnitRay, in row-major order.
  size_t n = 0;
  for (int row = 0; row < 30; ++row)
    for (int u = 0; u < 40; ++u) {
      const float r = m.range.at(u, row);
      if (!(r > 0.0f)) continue;
      ASSERT_LT(n, fast.size());
      const Eigen::Vector3d want = double(r) * m.intrinsics.UnitRay(u, row);
      EXPECT_TRUE(fast[n] == want) << u << "," << row;
      EXPECT_EQ(idx[n], row * 40 + u);
      ++n;
    }
  EXPECT_EQ(fast.size(), n);
  EXPECT_EQ(n, 40u * 30u - 240u);  // every fifth pixel has no data
  EXPECT_TRUE(BackProject(m) == fast);
  // An image whose size is not the intrinsics' keeps the per-pixel rays of before.
  Measurement odd = m;
  odd.range = ImageF(3, 2, 1.0f);
  const auto pts = BackProject(odd, table);
  ASSERT_EQ(pts.size(), 6u);
  EXPECT_TRUE(pts[4] == 1.0 * m.intrinsics.UnitRay(1, 1));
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
