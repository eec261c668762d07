#include "ceilsim/explore/coverage.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/explore/exploration_run.h"

namespace ceilsim {
namespace {

// A 2 m x 2 m box of 0.025 m cells with one-cell walls: free interior [0.025, 1.975]^2.
World Box() {
  World w;
  w.cols = w.rows = 80;
  w.scale = 0.025;
  w.wall.assign(80 * 80, 0);
  for (int i = 0; i < 80; ++i) w.wall[size_t(i)] = w.wall[size_t(79 * 80 + i)] = w.wall[size_t(i * 80)] = w.wall[size_t(i * 80 + 79)] = 1;
  w.source = "box";
  w.Finalize();
  return w;
}

TEST(CoverageTest, ReachableFloorIsTheRoomLessItsFourCorners) {
  // A disc of radius r sweeping a square room misses r^2 (1 - pi/4) in each corner:
  // 1.95^2 - 4 * 0.04 * (1 - pi/4) = 3.8025 - 0.0343 = 3.7682 m^2; on cell centres a corner
  // loses a little more (the centre cells stop 0.2125 m from the wall face, not 0.2 m).
  const World w = Box();
  const CoverageScorer s(w, {1.0, 1.0, 0.0}, 0.2);
  const double analytic = 1.95 * 1.95 - 4 * 0.04 * (1 - M_PI / 4);
  EXPECT_LE(s.reachable_area(), analytic);
  EXPECT_GE(s.reachable_area(), analytic - 0.04);
  auto reachable = [&](double x, double y) {
    const Eigen::Vector2i c = w.CellOf(x, y);
    return s.reachable()[size_t(c.y()) * w.cols + c.x()] != 0;
  };
  EXPECT_TRUE(reachable(0.0375, 1.0));    // the strip along the wall is touched by the disc
  EXPECT_TRUE(reachable(1.0, 1.9625));
  EXPECT_FALSE(reachable(0.0375, 0.0375));  // the corner is not
  EXPECT_FALSE(reachable(0.0125, 1.0));     // a wall cell
}

TEST(CoverageTest, ScoreIsTheShareOfReachableCellsMarkedFree) {
  const World w = Box();
  const CoverageScorer s(w, {1.0, 1.0, 0.0}, 0.2);
  OccupancyGridOptions o;
  OccupancyGrid g(o, Eigen::Vector2d::Zero(), 40, 40);  // 0.05 m cells over the box
  EXPECT_EQ(s.Score(g), 0.0);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 20; ++x) g.Set({x, y}, CellState::kFree);  // x < 1.0: the west half
  EXPECT_NEAR(s.Score(g), 0.5, 1e-12);                               // the room is symmetric
  for (int y = 0; y < 40; ++y)
    for (int x = 20; x < 40; ++x) g.Set({x, y}, x == 30 ? CellState::kOccupied : CellState::kFree);
  EXPECT_NEAR(s.Score(g), 1.0 - 0.05 * 1.95 / s.reachable_area(), 1e-9);  // a 5 cm column is occupied
}

TEST(CoverageTest, BadParametersAreClearErrors) {
  const World w = Box();
  try {
    CoverageScorer s(w, {1.0, 1.0, 0.0}, -0.2);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("radius -0.2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CoverageScorer(w, {0.1, 1.0, 0.0}, 0.2), InputError);  // disc hits the west wall
  EXPECT_THROW(ChooseExploreStart(w, -1.0), InputError);
  EXPECT_THROW(ChooseExploreStart(w, 1.5), InputError);  // nothing fits a 3 m disc
  const PlanarPose p = ChooseExploreStart(w, 0.2);
  EXPECT_NEAR(p.x, 0.9875, 0.026);  // the middle of the room (ties broken towards the centre)
  EXPECT_NEAR(p.y, 0.9875, 0.026);
}

}  // namespace
}  // namespace ceilsim
