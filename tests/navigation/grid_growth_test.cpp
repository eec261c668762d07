// The growing grid and the incremental clearance (docs/navigation.md "Grid", "Clearance").
#include <gtest/gtest.h>

#include <random>

#include "ceilsim/navigation/clearance.h"
#include "ceilsim/navigation/occupancy_grid.h"

namespace ceilsim {
namespace {

OccupancyGridOptions Growing() {
  OccupancyGridOptions o;  // 0.05 m cells, +-25 m at first
  o.grow = true;
  o.grow_margin = 10.0;
  return o;
}

TEST(GridGrowthTest, GrowsEastThenWestKeepingEveryCellsWorldPosition) {
  OccupancyGrid g(Growing(), Eigen::Vector2d::Zero());
  ASSERT_EQ(g.cols(), 1000);  // x in [-25, 25)
  // A wall 2 m beyond the first extent, seen from x = 20: the box needs cell
  // floor((27.02 + 0.05 + 25) / 0.05) = 1041, so the grid grows to 1041 + 200 (10 m) + 1 cells.
  const Eigen::Vector3d s(20.0, 0.01, 0.5);
  g.InsertRays(s, {{27.02, 0.01, 0.3}, {27.02, 0.01, 0.4}});
  EXPECT_EQ(g.cols(), 1242);
  EXPECT_EQ(g.rows(), 1000);
  EXPECT_EQ(g.growths(), 1);
  EXPECT_EQ(g.total_shift(), (GridCell{0, 0}));
  EXPECT_DOUBLE_EQ(g.origin().x(), -25.0);
  // The hit moved half a cell on (27.045) is in cell 1040, the ray before it free.
  EXPECT_EQ(g.CellOf(27.045, 0.01).x, 1040);
  EXPECT_EQ(g.StateAt(27.045, 0.01), CellState::kOccupied);
  EXPECT_EQ(g.StateAt(26.0, 0.01), CellState::kFree);  // beyond the old extent
  EXPECT_EQ(g.StateAt(20.1, 0.01), CellState::kFree);
  EXPECT_EQ(g.StateAt(27.2, 0.01), CellState::kUnknown);
  // Westwards: a footprint at x = -30 needs cell floor((-30.2 + 25) / 0.05) = -104, so 304 cells
  // (with the margin) are added on the west: origin -25 - 15.2 = -40.2, 1546 cells.
  g.MarkDiscFree(-30.0, 0.01, 0.2);
  EXPECT_EQ(g.total_shift(), (GridCell{304, 0}));
  EXPECT_EQ(g.cols(), 1546);
  EXPECT_NEAR(g.origin().x(), -40.2, 1e-9);
  EXPECT_EQ(g.CellOf(27.045, 0.01).x, 1344);
  EXPECT_EQ(g.StateAt(27.045, 0.01), CellState::kOccupied);  // the same world cell
  EXPECT_EQ(g.StateAt(26.0, 0.01), CellState::kFree);
  EXPECT_EQ(g.StateAt(-30.0, 0.01), CellState::kFree);
  EXPECT_EQ(g.touched_hi().x, 1344);
  EXPECT_EQ(g.CountState(CellState::kOccupied), 1u);
}

TEST(GridGrowthTest, StopsAtMaxCellsAndDropsWhatIsBeyond) {
  OccupancyGridOptions o = Growing();
  o.max_cells = 1100;
  OccupancyGrid g(o, Eigen::Vector2d::Zero());
  g.InsertRays({20.0, 0.01, 0.5}, {{40.02, 0.01, 0.3}, {40.02, 0.01, 0.3}});
  EXPECT_EQ(g.cols(), 1100);  // x up to 30 m
  EXPECT_EQ(g.StateAt(29.9, 0.01), CellState::kFree);
  EXPECT_EQ(g.StateAt(40.045, 0.01), CellState::kUnknown);  // dropped, no crash
  // A wild point far away does not make the grid huge either.
  g.InsertRays({0.0, 0.0, 0.5}, {{1e9, -1e9, 0.3}});
  EXPECT_LE(g.cols(), 1100);
  EXPECT_LE(g.rows(), 1100);
  // Without `grow` nothing grows.
  OccupancyGrid fixed(OccupancyGridOptions{}, Eigen::Vector2d::Zero());
  fixed.InsertRays({20.0, 0.01, 0.5}, {{27.02, 0.01, 0.3}});
  EXPECT_EQ(fixed.cols(), 1000);
  EXPECT_EQ(fixed.StateAt(24.9, 0.01), CellState::kFree);
  EXPECT_EQ(fixed.StateAt(25.1, 0.01), CellState::kUnknown);
}

TEST(GridGrowthTest, IncrementalClearanceEqualsTheWholeComputation) {
  // Random walls added in bursts; after each burst Update() on the dirty box must give exactly
  // what Compute() gives on the whole grid.
  OccupancyGridOptions o;
  o.resolution = 0.05;
  OccupancyGrid g(o, Eigen::Vector2d::Zero(), 120, 90);
  std::mt19937 rng(5);
  Clearance inc = Clearance::Compute(g, 0.45);
  g.TakeDirty();
  for (int burst = 0; burst < 6; ++burst) {
    const int x0 = int(rng() % 100), y0 = int(rng() % 70);
    for (int k = 0; k < 15; ++k) {
      const GridCell c{x0 + int(rng() % 20), y0 + int(rng() % 20)};
      g.Set(c, rng() % 3 ? CellState::kOccupied : CellState::kFree);
    }
    const auto d = g.TakeDirty();
    EXPECT_LE(d.first.x, d.second.x);
    inc.Update(g, d.first, d.second);
    const Clearance whole = Clearance::Compute(g, 0.45);
    int differ = 0;
    for (int y = 0; y < g.rows(); ++y)
      for (int x = 0; x < g.cols(); ++x) differ += inc.At({x, y}) != whole.At({x, y});
    EXPECT_EQ(differ, 0) << "burst " << burst;
  }
  // Nothing changed: the dirty box is empty and Update() leaves everything as it is.
  const auto d = g.TakeDirty();
  EXPECT_GT(d.first.x, d.second.x);
}

}  // namespace
}  // namespace ceilsim
