// Exploration that scales (issue 13, docs/navigation.md "No stall"): the grid grows past its first
// extent in a long corridor, and a frontier seen through a gap narrower than the robot is dropped.
#include <gtest/gtest.h>

#include "ceilsim/core/error.h"
#include "ceilsim/explore/exploration_run.h"
#include "ceilsim/explore/explorer.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {
namespace {

// A box of 0.05 m cells, outer walls one cell thick; `inner` marks extra wall cells.
template <class F>
World Box(int cols, int rows, const char* name, F inner) {
  World w;
  w.cols = cols;
  w.rows = rows;
  w.scale = 0.05;
  w.wall.assign(size_t(cols) * rows, 0);
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix)
      w.wall[size_t(iy) * cols + ix] =
          ix == 0 || iy == 0 || ix == cols - 1 || iy == rows - 1 || inner(ix, iy);
  w.source = name;
  w.Finalize();
  return w;
}

// A corner of a room on 0.05 m cells loses 8 cells to a 0.2 m disc: the nearest allowed centre
// is (0.275, 0.275) from the corner, and the cell centres farther than 0.2 m from every allowed
// centre are (0.075, 0.075 .. 0.225), (0.125 .. 0.225, 0.075) and (0.125, 0.125).
constexpr int kCornerCells = 8;

Scenario Quiet(double x, double y) {
  Scenario s = DefaultScenario();
  s.tour = false;
  s.camera.intrinsics.width = 64;
  s.camera.intrinsics.height = 48;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kOdometry;
  s.start = {x, y, 0.0};
  return s;
}

TEST(ExploreScaleTest, GridGrowsPastTheFirstExtentAlongA30MetreCorridor) {
  // 30 x 1.2 m inside (x in [0.05, 29.95), y in [0.05, 1.15)); the robot starts at x = 1, so the
  // first extent (+-25 m: x up to 26) ends 4 m short of the far wall.
  Scenario s = Quiet(1.0, 0.6);
  s.world = "corridor 30 m";
  Simulation sim(s, Box(600, 24, "corridor 30 m", [](int, int) { return false; }));
  ExploreOptions o;
  o.max_steps = 2500;
  const ExploreResult r = RunExploration(sim, o, 50);
  EXPECT_EQ(r.stop_reason, "no reachable frontier");
  EXPECT_EQ(r.bumps, 0);
  // 1000 cells first (x from -24 m); the first ray beyond x = 26 m grows it by what that ray
  // lacks (1 .. 80 cells: nothing lies beyond the far wall at x = 30 m) and the 10 m margin
  // (200 cells), which then holds the rest: 1201 .. 1280 cells, at least the 1080 to x = 30 m.
  EXPECT_EQ(r.grid_growths, 1);
  EXPECT_GE(r.grid_cols, 1201);
  EXPECT_LE(r.grid_cols, 1280);
  EXPECT_GE(r.coverage, 0.95);
  // The reachable floor, worked out: 598 x 22 free cells less 8 in each corner (kCornerCells).
  EXPECT_NEAR(r.reachable_area_m2, (598 * 22 - 4 * kCornerCells) * 0.0025, 1e-9);  // 32.81 m^2
  EXPECT_GT(r.path_length_m, 24.0);  // it drove to the far end
}

TEST(ExploreScaleTest, AFrontierBehindAGapNarrowerThanTheRobotIsDroppedAndTheRunEnds) {
  // Two 2 x 2 m rooms (x in [0.05, 2.05) and [2.15, 4.15)) joined by a 0.1 m slit in the middle
  // wall (x in [2.05, 2.15), y in [0.95, 1.05)): the camera sees the second room through it,
  // the 0.4 m robot cannot pass.
  Scenario s = Quiet(0.6, 1.0);
  s.world = "slit";
  Simulation sim(s, Box(84, 42, "slit", [](int ix, int iy) {
                   return (ix == 41 || ix == 42) && !(iy == 19 || iy == 20);
                 }));
  ExploreOptions o;
  o.max_steps = 1500;
  const ExploreResult r = RunExploration(sim, o, 50);
  EXPECT_EQ(r.stop_reason, "no reachable frontier");
  EXPECT_LT(r.steps, o.max_steps);
  EXPECT_GE(r.frontiers_left, 1);  // the second room's, never reached
  EXPECT_GE(r.frontier_cells_left, size_t(o.min_frontier_cells));
  EXPECT_EQ(r.bumps, 0);
  // Reachable: the first room only, 40 x 40 cells less 8 in each corner (the slit cells lie
  // 0.225 m from the nearest allowed centre, beyond the 0.2 m radius): 3.92 m^2.
  EXPECT_NEAR(r.reachable_area_m2, (40 * 40 - 4 * kCornerCells) * 0.0025, 1e-9);
  EXPECT_GE(r.coverage, 0.95);
}

TEST(ExploreScaleTest, NoStallOptionsAreChecked) {
  Scenario s = Quiet(0.6, 1.0);
  Simulation sim(s, Box(84, 42, "box", [](int, int) { return false; }));
  ExploreOptions o;
  o.progress_steps = 0;
  EXPECT_THROW(Explorer(sim, o), InputError);
  o = ExploreOptions{};
  o.stuck_turns = 0;
  EXPECT_THROW(Explorer(sim, o), InputError);
  o = ExploreOptions{};
  o.grid.grow_margin = 0.0;
  EXPECT_THROW(Explorer(sim, o), InputError);
}

}  // namespace
}  // namespace ceilsim
