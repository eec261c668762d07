#include "ceilsim/navigation/occupancy_grid.h"

#include <gtest/gtest.h>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

// 20 x 10 cells of 0.1 m from (0, 0); the sensor at (0.05, 0.55), 0.5 m high, in cell (0, 5).
OccupancyGrid Grid() {
  OccupancyGridOptions o;
  o.resolution = 0.1;  // band 0.06 .. 0.75 m, min_hits 2
  return OccupancyGrid(o, Eigen::Vector2d::Zero(), 20, 10);
}
const Eigen::Vector3d kSensor(0.05, 0.55, 0.5);

TEST(OccupancyGridTest, WallPointsInTheBandAreObstaclesAndTheRayBeforeThemIsFree) {
  OccupancyGrid g = Grid();
  // Two hits in cell (10, 5), moved 0.05 m on along their rays: still in cell 10.
  g.InsertRays(kSensor, {{1.02, 0.55, 0.3}, {1.03, 0.56, 0.4}});
  EXPECT_EQ(g.State({10, 5}), CellState::kOccupied);
  for (int x = 0; x < 10; ++x) EXPECT_EQ(g.State({x, 5}), CellState::kFree) << x;
  EXPECT_EQ(g.State({11, 5}), CellState::kUnknown);
  EXPECT_EQ(g.State({5, 4}), CellState::kUnknown);
  EXPECT_EQ(g.CountState(CellState::kFree), 10u);
  // One hit alone is not enough (min_hits = 2): the cell stays what the ray made it.
  OccupancyGrid h = Grid();
  h.InsertRays(kSensor, {{1.02, 0.55, 0.3}});
  EXPECT_EQ(h.State({10, 5}), CellState::kUnknown);
  // A wall face just before a cell border (x = 0.999): the hits go to the wall's cell 10 and
  // the cell in front of the face (9) stays free.
  OccupancyGrid f = Grid();
  f.InsertRays(kSensor, {{0.999, 0.55, 0.3}, {0.999, 0.56, 0.4}});
  EXPECT_EQ(f.State({10, 5}), CellState::kOccupied);
  EXPECT_EQ(f.State({9, 5}), CellState::kFree);
}

TEST(OccupancyGridTest, FloorPointsFreeTheirOwnCellAndCeilingRaysAreClippedAtTheBandTop) {
  OccupancyGrid g = Grid();
  g.InsertRays(kSensor, {{1.05, 0.55, -0.01}, {1.05, 0.55, 0.05}});  // floor and a 5 cm hump
  for (int x = 0; x <= 10; ++x) EXPECT_EQ(g.State({x, 5}), CellState::kFree) << x;
  EXPECT_EQ(g.State({11, 5}), CellState::kUnknown);
  // A ceiling point 3 m east, 2 m above the sensor: the ray leaves the band (0.75 m) after
  // t = 0.25 / 2 = 0.125, i.e. at x = 0.05 + 0.375 = 0.425, in cell 4.
  OccupancyGrid c = Grid();
  c.InsertRays(kSensor, {{3.05, 0.55, 2.5}});
  for (int x = 0; x <= 4; ++x) EXPECT_EQ(c.State({x, 5}), CellState::kFree) << x;
  EXPECT_EQ(c.State({5, 5}), CellState::kUnknown);
  // A diagonal ray: Bresenham from (0,5) to (4,9) visits exactly the diagonal.
  OccupancyGrid d = Grid();
  d.InsertRays(kSensor, {{0.45, 0.95, 0.0}});
  for (int k = 0; k <= 4; ++k) EXPECT_EQ(d.State({k, 5 + k}), CellState::kFree) << k;
  EXPECT_EQ(d.CountState(CellState::kFree), 5u);
}

TEST(OccupancyGridTest, RaysThroughACellBelowItsHitsOutvoteThem) {
  OccupancyGrid g = Grid();
  g.InsertRays(kSensor, {{0.52, 0.55, 0.4}, {0.53, 0.56, 0.4}});  // two stray hits in (5, 5)
  EXPECT_EQ(g.State({5, 5}), CellState::kOccupied);
  // Rays to a floor point at x = 1.55 cross cell 5 at z = 0.5 - 0.5 * 0.5 / 1.5 = 0.33 <= 0.4.
  g.InsertRays(kSensor, {{1.55, 0.55, 0.0}, {1.55, 0.55, 0.0}});
  EXPECT_EQ(g.State({5, 5}), CellState::kOccupied);  // 2 passes <= 1.0 * 2 hits
  g.InsertRays(kSensor, {{1.55, 0.55, 0.0}});
  EXPECT_EQ(g.State({5, 5}), CellState::kFree);  // 3 passes > 2 hits
  // A low obstacle (hits up to 0.07 m): rays crossing above it do not count.
  OccupancyGrid low = Grid();
  low.InsertRays(kSensor, {{0.52, 0.55, 0.07}, {0.53, 0.56, 0.065}});
  for (int k = 0; k < 10; ++k) low.InsertRays(kSensor, {{1.55, 0.55, 0.0}});
  EXPECT_EQ(low.State({5, 5}), CellState::kOccupied);
}

TEST(OccupancyGridTest, MarkedObstaclesStayOccupiedWhateverTheRaysSay) {
  OccupancyGrid g = Grid();
  g.MarkObstacle({5, 5});  // a bump: the robot touched something in cell (5, 5)
  EXPECT_EQ(g.State({5, 5}), CellState::kOccupied);
  for (int k = 0; k < 10; ++k) g.InsertRays(kSensor, {{1.55, 0.55, 0.0}});  // 10 rays through it
  EXPECT_EQ(g.State({5, 5}), CellState::kOccupied);
  EXPECT_EQ(g.State({4, 5}), CellState::kFree);
  g.Set({5, 5}, CellState::kFree);  // only a direct Set clears it
  EXPECT_EQ(g.State({5, 5}), CellState::kFree);
}

TEST(OccupancyGridTest, MapObstaclesNeedTheirCountAndTheBand) {
  OccupancyGrid g = Grid();
  g.InsertRays(kSensor, {{1.02, 0.55, 0.3}});  // one ray hit in cell (10, 5)
  g.SetObstaclesFromMap(
      {{1.05, 0.55, 0.3}, {0.55, 0.55, 0.2}, {0.35, 0.55, 1.5}, {0.25, 0.55, 0.01}},
      {1, 2, 50, 50});
  EXPECT_EQ(g.State({10, 5}), CellState::kUnknown);  // 1 ray hit, 1 map count: neither reaches 2
  EXPECT_EQ(g.State({5, 5}), CellState::kOccupied);  // count 2 in the band beats the free ray
  EXPECT_EQ(g.State({3, 5}), CellState::kFree);      // 1.5 m: above the robot
  EXPECT_EQ(g.State({2, 5}), CellState::kFree);      // 1 cm: floor
}

TEST(OccupancyGridTest, FootprintAndBadOptions) {
  OccupancyGrid g = Grid();
  g.MarkDiscFree(1.0, 0.5, 0.1);  // centres within 0.1 m of (1.0, 0.5): the 4 cells around it
  EXPECT_EQ(g.CountState(CellState::kFree), 4u);
  EXPECT_EQ(g.State({9, 4}), CellState::kFree);
  EXPECT_EQ(g.State({10, 5}), CellState::kFree);
  OccupancyGridOptions o;
  o.resolution = -0.05;
  try {
    OccupancyGrid bad(o, Eigen::Vector2d::Zero());
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.resolution = -0.05"), std::string::npos) << e.what();
  }
  o = {};
  o.obstacle_max_height = 0.01;
  EXPECT_THROW(OccupancyGrid(o, Eigen::Vector2d::Zero()), InputError);
  EXPECT_THROW(OccupancyGrid::FromText({"..", "."}), InputError);
  EXPECT_THROW(OccupancyGrid::FromText({".x"}), InputError);
}

}  // namespace
}  // namespace ceilsim
