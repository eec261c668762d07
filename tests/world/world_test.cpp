// World: Finalize()'s clearance transform and SurfaceDistance(), on hand-made grids.
#include "ceilsim/world/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

// A grid from rows written north first ('#' = wall), scale 1 m.
World Grid(const std::vector<std::string>& north_first) {
  World w;
  w.rows = int(north_first.size());
  w.cols = int(north_first[0].size());
  w.scale = 1.0;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) w.wall[size_t(iy) * w.cols + ix] = north_first[w.rows - 1 - iy][ix] == '#';
  w.Finalize();
  return w;
}

TEST(World, ClearanceIsChebyshevDistanceWithOutsideAsWall) {
  // One wall at (3, 1). Clearance = min(distance to the outside, Chebyshev distance to (3, 1)).
  const World w = Grid({".....", ".....", ".....", "...#.", "....."});
  const int expected[5][5] = {
      // iy = 0 first
      {1, 1, 1, 1, 1},
      {1, 2, 1, 0, 1},
      {1, 2, 1, 1, 1},
      {1, 2, 2, 2, 1},
      {1, 1, 1, 1, 1},
  };
  for (int iy = 0; iy < 5; ++iy)
    for (int ix = 0; ix < 5; ++ix) EXPECT_EQ(w.clearance[size_t(iy) * 5 + ix], expected[iy][ix]) << ix << "," << iy;
  const World open = Grid({".......", ".......", ".......", ".......", ".......", ".......", "......."});
  EXPECT_EQ(open.clearance[3 * 7 + 3], 4);  // centre of an empty 7x7
  EXPECT_EQ(open.clearance[1 * 7 + 2], 2);
}

TEST(World, FinalizeRejectsWorldsItCannotUse) {
  World w;
  w.cols = w.rows = 2;
  w.wall = {1, 1, 1, 1};
  w.source = "test.yaml";
  try {
    w.Finalize();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no free space"), std::string::npos);
  }
  w.wall = {0, 1, 1, 1};
  w.floor_offset = {0.0f, 0.0f, 3.0f, 0.0f};  // reaches the 2.5 m ceiling
  EXPECT_THROW(w.Finalize(), InputError);
  w.floor_offset = {0.0f};
  EXPECT_THROW(w.Finalize(), InputError);
  w.floor_offset = {0.0f, 0.0f, -0.5f, 0.25f};
  w.Finalize();
  EXPECT_DOUBLE_EQ(w.floor_min, -0.5);
  EXPECT_DOUBLE_EQ(w.floor_max, 0.25);
}

TEST(World, SurfaceDistanceInABox) {
  // Free box x, y in [1, 4], floor 0, ceiling 2.5.
  World w = Grid({"#####", "#...#", "#...#", "#...#", "#####"});
  EXPECT_DOUBLE_EQ(w.SurfaceDistance({2.5, 2.5, 1.0}, 3.0), 1.0);   // floor is nearest
  EXPECT_DOUBLE_EQ(w.SurfaceDistance({2.5, 2.5, 1.25}, 3.0), 1.25); // floor 1.25, ceiling 1.25, walls 1.5
  EXPECT_DOUBLE_EQ(w.SurfaceDistance({2.5, 2.5, 1.0}), 0.5);        // beyond max_search
  EXPECT_NEAR(w.SurfaceDistance({1.2, 2.5, 1.25}, 3.0), 0.2, 1e-12);   // west wall
  EXPECT_NEAR(w.SurfaceDistance({3.7, 2.5, 1.25}, 3.0), 0.3, 1e-12);   // east wall
  EXPECT_NEAR(w.SurfaceDistance({2.5, 2.5, 0.1}, 3.0), 0.1, 1e-12);    // floor
  EXPECT_NEAR(w.SurfaceDistance({2.5, 2.5, 2.3}, 3.0), 0.2, 1e-12);    // ceiling
  EXPECT_NEAR(w.SurfaceDistance({1.3, 3.6, 1.25}, 3.0), 0.3, 1e-12);   // north-west corner: west 0.3, north 0.4
  EXPECT_NEAR(w.SurfaceDistance({0.6, 2.5, 1.0}, 3.0), 0.4, 1e-12);    // inside the west wall
  // A voxel cube of side 0.2 at (2, 2, 0.5): from (2.1, 2.1, 1.0) its top is 0.3 away.
  VoxelObject o;
  o.nx = o.ny = o.nz = 1;
  o.voxel = 0.2;
  o.position = {2.0, 2.0, 0.5};
  o.filled = {1};
  w.objects.push_back(o);
  EXPECT_NEAR(w.SurfaceDistance({2.1, 2.1, 1.0}, 3.0), 0.3, 1e-12);
  EXPECT_NEAR(w.SurfaceDistance({2.5, 2.1, 0.6}, 3.0), 0.3, 1e-12);  // east face
  EXPECT_TRUE(w.Occupied({2.1, 2.1, 0.6}));
  EXPECT_FALSE(w.Occupied({2.1, 2.1, 0.71}));
}

// The search before the ring order: every cell of the (2 reach + 1)^2 square, walls only (no
// floor, ceiling or objects: the test compares the wall part, the rest is shared code).
double SquareSearchWalls(const World& w, const Eigen::Vector3d& p, double max_search) {
  double best = max_search;
  const Eigen::Vector2i c = w.CellOf(p.x(), p.y());
  const bool inside_wall = w.IsWall(c.x(), c.y());
  const int reach = int(std::ceil(max_search / w.scale)) + 1;
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      const int ix = c.x() + dx, iy = c.y() + dy;
      if (w.IsWall(ix, iy) == inside_wall) continue;
      const Eigen::Vector2d lo = w.CellMin(ix, iy), hi = lo + Eigen::Vector2d(w.scale, w.scale);
      const double ex = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
      const double ey = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
      double d = std::hypot(ex, ey);
      if (!inside_wall) {
        const double fz = w.FloorAt(c.x(), c.y());
        d = std::hypot(d, std::max({fz - p.z(), 0.0, p.z() - w.ceiling}));
      }
      best = std::min(best, d);
    }
  if (!inside_wall) {
    best = std::min(best, std::abs(p.z() - w.FloorAt(c.x(), c.y())));
    best = std::min(best, std::abs(w.ceiling - p.z()));
  }
  return best;
}

TEST(World, SurfaceDistanceRingSearchEqualsTheWholeSquareBitForBit) {
  // A 5 cm grid with scattered pillars and a step, points anywhere (inside walls, near and far
  // from surfaces, below the floor, above the ceiling): the ring search that stops early must
  // give the same double as searching the whole square.
  World w;
  w.cols = 120;
  w.rows = 90;
  w.scale = 0.05;
  w.origin = {-1.3, 0.7};
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  uint32_t state = 12345;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (size_t i = 0; i < w.wall.size(); ++i) w.wall[i] = next() % 97 == 0;
  for (int iy = 40; iy < 50; ++iy)
    for (int ix = 10; ix < 90; ++ix) w.wall[size_t(iy) * w.cols + ix] = 1;
  w.Finalize();
  int exact_hits = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d p(
        w.origin.x() - 0.2 + (next() % 65536) / 65536.0 * (w.cols * w.scale + 0.4),
        w.origin.y() - 0.2 + (next() % 65536) / 65536.0 * (w.rows * w.scale + 0.4),
        -0.2 + (next() % 65536) / 65536.0 * 3.0);
    for (const double search : {0.5, 0.12, 2.0}) {
      const double ring = w.SurfaceDistance(p, search), square = SquareSearchWalls(w, p, search);
      ASSERT_EQ(ring, square) << p.transpose() << " search " << search;
      exact_hits += ring < search;
    }
  }
  EXPECT_GT(exact_hits, 30000);  // most points found a surface within the search
}

}  // namespace
}  // namespace ceilsim
