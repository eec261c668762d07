#include "ceilsim/eval/seen_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <tuple>

namespace ceilsim::eval {
namespace {

// n pixels in one row, every ray along `dir`.
std::vector<Eigen::Vector3d> Rays(size_t n, const Eigen::Vector3d& dir) {
  return std::vector<Eigen::Vector3d>(n, dir);
}

ImageF Row(const std::vector<float>& ranges) {
  ImageF im(int(ranges.size()), 1, 0.0f);
  im.data = ranges;
  return im;
}

TEST(SeenSurface, FirstPointOfEachVoxelInPixelOrder) {
  // Voxels of 0.125 m (every value below is exact in binary), box [0, 1]^3, rays along +x.
  SeenSurface seen(0.125, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  const auto rays = Rays(4, Eigen::Vector3d::UnitX());
  // x = 0.0625 and 0.09375 share voxel 0, 0.28125 is voxel 2, 0 is no hit.
  seen.AddImage(Row({0.0625f, 0.09375f, 0.28125f, 0.0f}), rays, I);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen.points()[0], Eigen::Vector3d(0.0625, 0, 0));
  EXPECT_EQ(seen.points()[1], Eigen::Vector3d(0.28125, 0, 0));
  // Voxel 2 is seen already, voxel 1 is new, x = 5 lies outside the box (kept all the same),
  // voxel 0 is seen; infinity, NaN and negative ranges are no hits.
  seen.AddImage(Row({0.3125f, 0.15625f, 5.0f, 0.0625f}), rays, I);
  seen.AddImage(Row({std::numeric_limits<float>::infinity(), std::nanf(""), 5.0625f, -1.0f}), rays,
                I);
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen.points()[2], Eigen::Vector3d(0.15625, 0, 0));
  EXPECT_EQ(seen.points()[3], Eigen::Vector3d(5.0, 0, 0));
  // The camera moved: T = translation (0, 0.5, 0), rays along -x: x = -0.0625 and -0.125 lie
  // in voxel -1 (floor(-0.5), floor(-1.0)), x = -0.1875 in voxel -2, all outside the box.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0.5, 0);
  seen.AddImage(Row({0.0625f, 0.125f, 0.1875f}), Rays(3, -Eigen::Vector3d::UnitX()), T);
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_EQ(seen.points()[4], Eigen::Vector3d(-0.0625, 0.5, 0));
  EXPECT_EQ(seen.points()[5], Eigen::Vector3d(-0.1875, 0.5, 0));
  EXPECT_EQ(seen.Index(-0.125), -1);
  EXPECT_EQ(seen.Index(-0.1250001), -2);
  EXPECT_EQ(seen.Index(1e300), (1 << 20) - 2);  // clamped, as the map's cell keys
  seen.Clear();
  EXPECT_EQ(seen.size(), 0u);
  seen.AddImage(Row({0.0625f}), Rays(1, Eigen::Vector3d::UnitX()), I);
  EXPECT_EQ(seen.size(), 1u);
}

TEST(SeenSurface, EqualsTheSetOfVoxelsForAnyThreadCount) {
  // 12 frames of 64 x 48 pixels from random poses in a 4 x 3 x 2.5 m box, ranges 0.3..6 m with
  // holes, voxels of 2 cm; the box given to SeenSurface is smaller than the scene, so some
  // voxels go to the hash set. The reference keeps (i, j, k) in a std::set and the first point
  // of each new voxel, pixel by pixel.
  const int W = 64, H = 48;
  std::vector<Eigen::Vector3d> rays;
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u)
      rays.push_back(
          Eigen::Vector3d(60.0, W / 2.0 - (u + 0.5), H / 2.0 - (row + 0.5)).normalized());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ImageF> images;
  std::vector<Eigen::Isometry3d> poses;
  for (int f = 0; f < 12; ++f) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(4.0 * unit(rng), 3.0 * unit(rng), 2.5 * unit(rng));
    T.linear() =
        Eigen::AngleAxisd(6.3 * unit(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        Eigen::AngleAxisd(0.5 * unit(rng) - 0.25, Eigen::Vector3d::UnitY()).toRotationMatrix();
    ImageF im(W, H, 0.0f);
    // A smooth surface (neighbours share voxels, as in a real image) with steps and holes.
    const double base = 0.3 + 5.0 * unit(rng);
    for (int row = 0; row < H; ++row)
      for (int u = 0; u < W; ++u)
        im.at(u, row) =
            unit(rng) < 0.1 ? 0.0f : float(base + 0.01 * u + 0.02 * row + ((u / 16) % 2) * 0.4);
    images.push_back(im);
    poses.push_back(T);
  }
  const double r = 0.02;
  std::set<std::tuple<int, int, int>> voxels;
  std::vector<Eigen::Vector3d> want;
  auto index = [r](double v) { return int(std::floor(v / r)); };
  for (size_t f = 0; f < images.size(); ++f)
    for (size_t i = 0; i < rays.size(); ++i) {
      const float d = images[f].data[i];
      if (!(d > 0.0f)) continue;
      const Eigen::Vector3d p = poses[f] * (double(d) * rays[i]);
      if (voxels.insert({index(p.x()), index(p.y()), index(p.z())}).second) want.push_back(p);
    }
  ASSERT_GT(want.size(), 5000u);
  for (int threads : {1, 2, 4}) {
    SeenSurface seen(r, Eigen::Vector3d(1, 1, 0.5), Eigen::Vector3d(3, 2.5, 2));
    for (size_t f = 0; f < images.size(); ++f) seen.AddImage(images[f], rays, poses[f], threads);
    ASSERT_EQ(seen.size(), want.size()) << threads << " threads";
    for (size_t k = 0; k < want.size(); ++k) ASSERT_EQ(seen.points()[k], want[k]) << k;
  }
  // No box at all (every voxel in the hash set): the same points.
  SeenSurface unbounded(r, Eigen::Vector3d::Constant(-1e300), Eigen::Vector3d::Constant(1e300));
  for (size_t f = 0; f < images.size(); ++f) unbounded.AddImage(images[f], rays, poses[f], 2);
  EXPECT_EQ(unbounded.points(), want);
}

}  // namespace
}  // namespace ceilsim::eval
