// The default apartment (docs/world.md): the numbers the robot's tour is written against.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ceilsim/world/world_loader.h"

namespace ceilsim {
namespace {

const World& Default() {
  static const World w = DefaultWorld();
  return w;
}

bool Wall(double x, double y) { return Default().Occupied({x, y, 1.0}); }

TEST(DefaultWorld, SizeScaleAndExtent) {
  const World& w = Default();
  EXPECT_EQ(w.cols, 400);
  EXPECT_EQ(w.rows, 320);
  EXPECT_DOUBLE_EQ(w.scale, 0.025);
  EXPECT_NEAR(w.Extent().x(), 10.0, 1e-12);
  EXPECT_NEAR(w.Extent().y(), 8.0, 1e-12);
  EXPECT_EQ(w.origin, Eigen::Vector2d(0, 0));
  EXPECT_DOUBLE_EQ(w.floor, 0.0);
  EXPECT_DOUBLE_EQ(w.ceiling, 2.5);
  EXPECT_EQ(w.source, "default");
  EXPECT_TRUE(w.warnings.empty());
  // Wall pixels: outer ring 400*320 - 392*312 = 5696, vertical wall 4 * (312 - 80) = 928,
  // horizontal wall 4 * (196 - 40) = 624, thin wall 192 - 40 = 152, square pillar 16 * 16 = 256,
  // round pillar 316 (cells with centres within 10 cells of a cell corner). Free: 120028 cells.
  EXPECT_NEAR(w.FreeArea(), 120028 * 0.025 * 0.025, 1e-9);
}

TEST(DefaultWorld, WallsDoorsAndPillars) {
  EXPECT_TRUE(Wall(0.05, 4.0));   // outer walls, 0.1 m thick
  EXPECT_TRUE(Wall(9.95, 4.0));
  EXPECT_TRUE(Wall(3.0, 0.05));
  EXPECT_TRUE(Wall(3.0, 7.95));
  EXPECT_FALSE(Wall(0.11, 3.0));
  EXPECT_FALSE(Wall(9.89, 3.0));
  // Vertical wall x in [5.0, 5.1), doors y in [1.5, 2.5) and [5.5, 6.5).
  EXPECT_TRUE(Wall(5.01, 1.0));
  EXPECT_TRUE(Wall(5.09, 4.0));
  EXPECT_TRUE(Wall(5.05, 7.0));
  EXPECT_FALSE(Wall(4.99, 1.0));
  EXPECT_FALSE(Wall(5.11, 1.0));
  EXPECT_FALSE(Wall(5.05, 1.51));
  EXPECT_FALSE(Wall(5.05, 2.0));
  EXPECT_FALSE(Wall(5.05, 2.49));
  EXPECT_TRUE(Wall(5.05, 2.51));
  EXPECT_TRUE(Wall(5.05, 1.49));
  EXPECT_FALSE(Wall(5.05, 6.0));
  EXPECT_TRUE(Wall(5.05, 5.49));
  EXPECT_TRUE(Wall(5.05, 6.51));
  // Horizontal wall y in [4.0, 4.1) for x < 5, door x in [2.0, 3.0).
  EXPECT_TRUE(Wall(1.0, 4.05));
  EXPECT_TRUE(Wall(4.9, 4.01));
  EXPECT_FALSE(Wall(1.0, 3.99));
  EXPECT_FALSE(Wall(1.0, 4.11));
  EXPECT_FALSE(Wall(2.5, 4.05));
  EXPECT_TRUE(Wall(1.99, 4.05));
  EXPECT_TRUE(Wall(3.01, 4.05));
  // Thin wall y in [4.5, 4.525) for x in [5.1, 10), door x in [7.0, 8.0).
  EXPECT_TRUE(Wall(6.0, 4.5125));
  EXPECT_TRUE(Wall(9.0, 4.5125));
  EXPECT_FALSE(Wall(6.0, 4.49));
  EXPECT_FALSE(Wall(6.0, 4.53));
  EXPECT_FALSE(Wall(7.5, 4.5125));
  EXPECT_TRUE(Wall(6.99, 4.5125));
  EXPECT_TRUE(Wall(8.01, 4.5125));
  // Square pillar x, y in [7.5, 7.9) x [1.5, 1.9).
  EXPECT_TRUE(Wall(7.7, 1.7));
  EXPECT_TRUE(Wall(7.51, 1.51));
  EXPECT_TRUE(Wall(7.89, 1.89));
  EXPECT_FALSE(Wall(7.49, 1.7));
  EXPECT_FALSE(Wall(7.91, 1.7));
  EXPECT_FALSE(Wall(7.7, 1.91));
  // Round pillar, radius 0.25 at (2.5, 6.0).
  EXPECT_TRUE(Wall(2.5, 6.0));
  EXPECT_TRUE(Wall(2.74, 6.0));
  EXPECT_TRUE(Wall(2.5, 5.76));
  EXPECT_FALSE(Wall(2.77, 6.0));
  EXPECT_FALSE(Wall(2.5 + 0.19, 6.0 + 0.19));  // 0.269 m from the centre
  // Room centres are free.
  EXPECT_FALSE(Wall(2.5, 3.0));
  EXPECT_FALSE(Wall(1.5, 7.0));
  EXPECT_FALSE(Wall(7.0, 3.0));
  EXPECT_FALSE(Wall(7.0, 6.0));
}

TEST(DefaultWorld, TeacupOnTheFloor) {
  const World& w = Default();
  ASSERT_EQ(w.objects.size(), 1u);
  const VoxelObject& cup = w.objects[0];
  EXPECT_EQ(cup.nx, 10);
  EXPECT_EQ(cup.ny, 8);
  EXPECT_EQ(cup.nz, 7);
  EXPECT_DOUBLE_EQ(cup.voxel, 0.01);
  EXPECT_TRUE(cup.position.isApprox(Eigen::Vector3d(1.0, 1.0, 0.0)));
  EXPECT_EQ(w.FloorAt(40, 40), 0.0);  // flat floor under the cup
  EXPECT_TRUE(w.Occupied({1.005, 1.035, 0.035}));   // west side of the cup wall
  EXPECT_TRUE(w.Occupied({1.075, 1.045, 0.065}));   // east side, top layer
  EXPECT_TRUE(w.Occupied({1.04, 1.04, 0.005}));     // the bottom
  EXPECT_FALSE(w.Occupied({1.04, 1.04, 0.03}));     // hollow inside
  EXPECT_FALSE(w.Occupied({1.04, 1.04, 0.075}));    // above the rim
  EXPECT_TRUE(w.Occupied({1.095, 1.035, 0.03}));    // the handle's grip
  EXPECT_TRUE(w.Occupied({1.085, 1.045, 0.015}));   // lower arm
  EXPECT_FALSE(w.Occupied({1.085, 1.035, 0.03}));   // the hole of the handle
  EXPECT_FALSE(w.Occupied({1.095, 1.015, 0.03}));   // beside the handle
  EXPECT_FALSE(w.Occupied({0.995, 1.04, 0.03}));    // just west of the cup
}

// The height map stores the raised-cosine bumps of tools/draw_world in steps of 2^-11 m.
double Bump(double x, double y, double cx, double cy, double height) {
  const double r = std::hypot(x - cx, y - cy);
  return r >= 0.5 ? 0.0 : height * 0.5 * (1.0 + std::cos(std::numbers::pi * r / 0.5));
}

TEST(DefaultWorld, FlatFloorHumpAndPit) {
  const World& w = Default();
  const double step = 1.0 / 2048.0;
  EXPECT_EQ(w.FloorAt(40, 40), 0.0);  // exactly zero where flat
  EXPECT_EQ(w.FloorAt(300, 300), 0.0);
  EXPECT_EQ(w.FloorAt(200, 80), 0.0);
  EXPECT_NEAR(w.floor_max, 0.05, step);
  EXPECT_NEAR(w.floor_min, -0.05, step);
  // Hump at (2.5, 2.0), pit at (7.5, 6.2): peak 5 cm.
  const Eigen::Vector2i hump = w.CellOf(2.5, 2.0), pit = w.CellOf(7.5, 6.2);
  EXPECT_NEAR(w.FloorAt(hump.x(), hump.y()), 0.05, 0.001);
  EXPECT_NEAR(w.FloorAt(pit.x(), pit.y()), -0.05, 0.001);
  EXPECT_TRUE(w.Occupied({2.5, 2.0, 0.045}));
  EXPECT_FALSE(w.Occupied({2.5, 2.0, 0.052}));
  EXPECT_FALSE(w.Occupied({7.5, 6.2, -0.045}));
  // Along a line through each centre, every cell matches the bump within half a step.
  for (int ix = 70; ix < 130; ++ix) {
    const double x = (ix + 0.5) * 0.025, y = (hump.y() + 0.5) * 0.025;
    EXPECT_NEAR(w.FloorAt(ix, hump.y()), Bump(x, y, 2.5, 2.0, 0.05), step / 2 + 1e-9) << ix;
  }
  for (int iy = pit.y() - 30; iy < pit.y() + 30; ++iy) {
    const double x = (pit.x() + 0.5) * 0.025, y = (iy + 0.5) * 0.025;
    EXPECT_NEAR(w.FloorAt(pit.x(), iy), Bump(x, y, 7.5, 6.2, -0.05), step / 2 + 1e-9) << iy;
  }
}

TEST(DefaultWorld, LoadWorldOrDefault) {
  const World w = LoadWorldOrDefault("default");
  EXPECT_EQ(w.cols, 400);
  EXPECT_EQ(w.wall, Default().wall);
}

}  // namespace
}  // namespace ceilsim
