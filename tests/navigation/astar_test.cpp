#include "ceilsim/navigation/astar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

// A point robot on a hand-drawn grid: radius tiny so that only occupied cells block.
PlannerOptions Point() {
  PlannerOptions o;
  o.robot_radius = 0.001;
  o.safety_margin = 0.0;
  o.inflation_margin = 0.0;
  o.inflation_cost = 0.0;
  return o;
}

TEST(AStarTest, OpenGridShortestPathIsTheOctileDistance) {
  const OccupancyGrid g = OccupancyGrid::FromText({
      "..........",
      "..........",
      "..........",
      "..........",
      "..........",
  }, 0.1);
  const Clearance c = Clearance::Compute(g, 0.5);
  // (0,0) -> (9,4): 4 diagonal + 5 straight steps = 5 + 4 sqrt 2 cells of 0.1 m.
  const Path p = PlanPath(g, c, {0, 0}, {9, 4}, Point());
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length, 0.1 * (5 + 4 * std::sqrt(2.0)), 1e-9);
  EXPECT_NEAR(p.length, 0.1 * OctileDistance({0, 0}, {9, 4}), 1e-9);
  EXPECT_EQ(p.cells.front(), (GridCell{0, 0}));
  EXPECT_EQ(p.cells.back(), (GridCell{9, 4}));
  EXPECT_EQ(p.cells.size(), 10u);  // max(|dx|, |dy|) + 1 cells
}

TEST(AStarTest, GoesAroundAWallWithoutCuttingCorners) {
  // Start (1,2), goal (5,2), a wall in column 3 from y = 0 to y = 3. Diagonal steps may not cut
  // the wall's corner (3,3), so the shortest way is (1,2) -> (2,3) diagonal, up to (2,4), right
  // to (4,4), (5,3) diagonal, down to (5,2): 4 + 2 sqrt 2 cells.
  const OccupancyGrid g = OccupancyGrid::FromText({
      ".......",  // y = 4
      "...#...",  // y = 3
      "...#...",  // y = 2
      "...#...",  // y = 1
      "...#...",  // y = 0
  }, 1.0);
  const Clearance c = Clearance::Compute(g, 2.0);
  const Path p = PlanPath(g, c, {1, 2}, {5, 2}, Point());
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length, 4.0 + 2.0 * std::sqrt(2.0), 1e-9);
  for (const GridCell& cell : p.cells) EXPECT_NE(g.State(cell), CellState::kOccupied);
}

TEST(AStarTest, NoPathThroughAGapNarrowerThanTheInflatedRobot) {
  // A wall across the grid with a one-cell (0.05 m) gap; a robot of radius 0.2 m needs the gap
  // cell's clearance > 0.25 m, but the gap cell is half a cell from the wall squares beside it.
  std::vector<std::string> rows(21, std::string(21, '.'));
  for (int x = 0; x < 21; ++x) rows[10][size_t(x)] = x == 10 ? '.' : '#';
  const OccupancyGrid g = OccupancyGrid::FromText(rows, 0.05);
  PlannerOptions o;  // radius 0.2, safety 0.05
  const Clearance c = Clearance::Compute(g, o.ClearanceCap());
  EXPECT_NEAR(c.At({10, 10}), 0.025, 1e-6);  // half a cell to the neighbouring squares
  EXPECT_FALSE(PlanPath(g, c, {10, 2}, {10, 18}, o).found);
  // A point robot goes straight through the gap: 16 cells of 0.05 m.
  const Clearance cp = Clearance::Compute(g, 0.5);
  const Path p = PlanPath(g, cp, {10, 2}, {10, 18}, Point());
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.length, 16 * 0.05, 1e-9);
}

TEST(AStarTest, InflationCostPushesThePathOffTheWall) {
  // A 4 m x 2 m room at 0.05 m, walls one cell thick. Row y = 8 has clearance 7.5 cells =
  // 0.375 m: outside the hard zone (0.25 m) but inside the soft one (0.4 m), each step into it
  // costing 1 + 4 (0.4 - 0.375) / 0.15 = 5/3 times its length. Row 9 (0.425 m) costs nothing
  // extra, so the cheapest path leaves row 8 at once: 2 diagonals + 58 straight steps.
  std::vector<std::string> rows(40, std::string(80, '.'));
  for (auto& r : rows) r[0] = r[79] = '#';
  rows[0] = rows[39] = std::string(80, '#');
  const OccupancyGrid g = OccupancyGrid::FromText(rows, 0.05);
  PlannerOptions o;
  const Clearance c = Clearance::Compute(g, o.ClearanceCap());
  const Path p = PlanPath(g, c, {10, 8}, {70, 8}, o);
  ASSERT_TRUE(p.found);
  for (const GridCell& cell : p.cells) EXPECT_GT(c.At(cell), o.HardRadius());
  EXPECT_GE(p.cost, p.length);
  EXPECT_NEAR(c.At({10, 8}), 0.375, 1e-6);
  EXPECT_NEAR(p.length, 0.05 * (58 + 2 * std::sqrt(2.0)), 1e-9);
  EXPECT_NEAR(p.cost, 0.05 * (58 + std::sqrt(2.0) + std::sqrt(2.0) * 5.0 / 3.0), 1e-6);
}

TEST(AStarTest, GoalInAWallOrNegativeRadiusIsAClearError) {
  const OccupancyGrid g = OccupancyGrid::FromText({"....", ".#..", "...."}, 0.1);
  const Clearance c = Clearance::Compute(g, 0.5);
  try {
    PlanPath(g, c, {0, 0}, {1, 1}, Point());
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("goal cell (1, 1) is in an obstacle"), std::string::npos) << e.what();
  }
  PlannerOptions bad = Point();
  bad.robot_radius = -0.2;
  try {
    PlanPath(g, c, {0, 0}, {3, 2}, bad);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.robot_radius = -0.2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PlanPath(g, c, {0, 0}, {9, 9}, Point()), InputError);  // outside the grid
  EXPECT_THROW(Clearance::Compute(g, -1.0), InputError);
  const OccupancyGrid unknown = OccupancyGrid::FromText({"..?"}, 0.1);
  EXPECT_THROW(PlanPath(unknown, Clearance::Compute(unknown, 0.5), {0, 0}, {2, 0}, Point()), InputError);
}

TEST(AStarTest, PathCostsMatchAStarAndMarkUnreachable) {
  const OccupancyGrid g = OccupancyGrid::FromText({
      "....#...",
      "....#...",
      "....#...",
  }, 1.0);
  const Clearance c = Clearance::Compute(g, 2.0);
  const std::vector<double> costs = PathCosts(g, c, {0, 0}, Point());
  EXPECT_NEAR(costs[g.Index({3, 2})], 1 + 2 * std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(std::isinf(costs[g.Index({6, 1})]));
  EXPECT_FALSE(PlanPath(g, c, {0, 0}, {6, 1}, Point()).found);
}

}  // namespace
}  // namespace ceilsim
