#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <functional>

#include "ceilsim/core/error.h"
#include "ceilsim/explore/exploration_run.h"
#include "ceilsim/explore/explorer.h"
#include "ceilsim/explore/grid_image.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {
namespace {

// Two rooms, 4 m x 3 m inside: 0.025 m cells, outer walls 0.05 m, a 0.05 m wall at x = 2 m
// with a 0.8 m door (y in [1.1, 1.9)).
World TwoRooms() {
  World w;
  w.cols = 164;
  w.rows = 124;
  w.scale = 0.025;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const bool outer = ix < 2 || iy < 2 || ix >= w.cols - 2 || iy >= w.rows - 2;
      const double y = (iy + 0.5) * w.scale;
      const bool middle = (ix == 81 || ix == 82) && !(y >= 1.1 + 0.05 && y < 1.9 + 0.05);
      w.wall[size_t(iy) * w.cols + ix] = outer || middle;
    }
  w.source = "two rooms";
  w.Finalize();
  return w;
}

// CEILSIM_NAV_DEBUG=DIR writes the final grid of each run there.
std::function<void(const Explorer&, const CoverageScorer&)> Debug(const std::string& name) {
  const char* dir = std::getenv("CEILSIM_NAV_DEBUG");
  if (!dir) return {};
  return [=](const Explorer& ex, const CoverageScorer&) {
    WriteExplorerGrid(std::string(dir) + "/" + name + ".png", ex);
  };
}

Scenario Small(bool noise) {
  Scenario s = DefaultScenario();
  s.world = "two rooms";
  s.tour = false;
  s.camera.intrinsics.width = 64;
  s.camera.intrinsics.height = 48;
  if (!noise) {
    s.camera.noise = SensorNoise{};
    s.odometry = OdometryNoise{};
    s.localization.mode = LocalizationMode::kOdometry;
  }
  s.start = {1.0, 1.0, 0.0};
  return s;
}

TEST(ExploreTest, TwoRoomsFullyCoveredWithoutBumps) {
  Simulation sim(Small(false), TwoRooms());
  const auto t0 = std::chrono::steady_clock::now();
  const ExploreResult r = RunExploration(sim, ExploreOptions{}, 10, {}, Debug("quiet"));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.stop_reason, "no reachable frontier");
  // Full coverage: all but a few cells seen (0.0013 m^2 measured). What is marked occupied is
  // the middle wall's share of the 0.05 m grid: the wall spans x in [2.025, 2.075) and the grid
  // (origin start - 25 m) has borders at 2.0, 2.05, 2.1, so at most two strips of 0.025 m along
  // the wall's 2.2 m (3 m less the door) lie in cells it touches: 0.11 m^2 (0.069 measured).
  // The outer walls lie on grid borders.
  // Left unknown: 0.0013 m^2 before frontier cells still open after two looks were dropped
  // (ExploreOptions::max_frontier_tries, issue 13); 0.011 m^2 since (18 world cells at wall feet).
  EXPECT_LE(r.missed_unknown_m2, 0.02);
  EXPECT_LE(r.missed_occupied_m2, 2 * 0.025 * 2.2 + 1e-9);
  EXPECT_GE(r.coverage, 1.0 - (0.02 + 0.11) / r.reachable_area_m2);  // 0.989
  EXPECT_EQ(r.bumps, 0);
  EXPECT_GT(r.path_length_m, 0.5);
  EXPECT_LT(s, 30.0);
  // The coverage curve starts at what the first view and the spin show and never decreases
  // by more than the odd cell re-labelled occupied.
  ASSERT_GE(r.samples.size(), 2u);
  EXPECT_EQ(r.samples.front().step, 0);
  EXPECT_EQ(r.samples.back().step, r.steps);
  for (size_t i = 1; i < r.samples.size(); ++i)
    EXPECT_GE(r.samples[i].coverage, r.samples[i - 1].coverage - 0.01);
}

TEST(ExploreTest, WithKinectNoiseOdometryNoiseAndIcp) {
  Scenario sc = Small(true);
  // ICP needs more than 64 x 48 pixels to stay locked: 128 x 96 ended 0.04 m off (96 x 72:
  // 0.095 m, 80 x 60: 0.104 m; 160 x 120: 0.05 m at 1.5 times the CPU time).
  sc.camera.intrinsics.width = 128;
  sc.camera.intrinsics.height = 96;
  // The ICP settings this test was measured with (a tighter prior than the default tour's).
  sc.localization.prior_effective_points = 10;
  sc.localization.max_correspondence = 0.15;
  Simulation sim(sc, TwoRooms());
  sim.set_landmark_score_every(0);  // scoring the landmark detector is not this test's business
  const ExploreResult r = RunExploration(sim, ExploreOptions{}, 10, {}, Debug("noisy"));
  EXPECT_GE(r.coverage, 0.95);
  EXPECT_EQ(r.bumps, 0);
  EXPECT_LT(r.final_position_error_m, 0.1);
}

// A narrow room with a narrow door, as in the corridor plan's north-east room (2026-12-22):
// 2.5 x 2.5 m inside (0.025 m cells, outer walls 0.05 m). Room A: x in [0.05, 0.80] (0.75 m
// wide), y in [1.0, 2.55], its east wall x in [0.80, 0.85); its south wall y in [0.95, 1.0)
// holds the door x in [0.20, 0.80): 0.6 m wide, flush with the east wall. South of it and
// east of A one L-shaped room. The robot (0.2 m radius, hard radius 0.25 m) starts in A.
World NarrowDoor() {
  World w;
  w.cols = 104;
  w.rows = 104;
  w.scale = 0.025;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const bool outer = ix < 2 || iy < 2 || ix >= w.cols - 2 || iy >= w.rows - 2;
      const bool east = (ix == 32 || ix == 33) && iy >= 38;            // x 0.80 .. 0.85
      const bool south = (iy == 38 || iy == 39) && ix >= 2 && ix < 8;  // y 0.95 .. 1.0, x < 0.2
      w.wall[size_t(iy) * w.cols + ix] = outer || east || south;
    }
  w.source = "narrow door";
  w.Finalize();
  return w;
}

TEST(ExploreTest, OutOfANarrowRoomThroughA06MetreDoorWithKinectNoise) {
  Scenario sc = Small(true);
  sc.world = "narrow door";
  sc.camera.intrinsics.width = 128;
  sc.camera.intrinsics.height = 96;
  sc.localization.prior_effective_points = 10;
  sc.localization.max_correspondence = 0.15;
  // The grid's cell borders (start - 25 m + k 0.05 m) at x = 0.175, 0.225, ...: the door's
  // edges 0.2 and 0.8 are cell centres, as the corridor plan's were. Of the door's 12 free
  // cells (x 0.2 .. 0.8) the two in the middle have clearance 0.275 m > 0.25: a path 0.1 m
  // wide. One cell of noise on either jamb, learnt for good, closes it.
  sc.start = {0.475, 2.0, -kPi / 2};
  Simulation sim(sc, NarrowDoor());
  sim.set_landmark_score_every(0);
  ExploreOptions o;
  o.max_steps = 1500;
  const ExploreResult r = RunExploration(sim, o, 10, {}, Debug("narrow_door"));
  // Room A is 0.75 x 1.55 = 1.16 m^2 of the 6.2 m^2 of floor: out of it, or below 20 %.
  // (With recent_vote off this run gets out too, on 2026-12-22: it guards the narrow door, it
  // does not reproduce the corridor plan's closing, which the plan's own run shows.)
  EXPECT_GE(r.coverage, 0.9) << r.stop_reason;
  EXPECT_EQ(r.bumps, 0);
}

TEST(ExploreTest, MaxStepsStopsAndBadOptionsAreClearErrors) {
  Simulation sim(Small(false), TwoRooms());
  ExploreOptions o;
  o.max_steps = 5;
  Explorer ex(sim, o);
  while (ex.Step()) {
  }
  EXPECT_EQ(ex.steps(), 5);
  EXPECT_EQ(ex.stop_reason(), "max_steps");
  // Every bad option names its field and value.
  struct Bad {
    std::function<void(ExploreOptions&)> set;
    const char* message;
  };
  const Bad cases[] = {
      {[](ExploreOptions& b) { b.step_distance = 0.5; }, "explore.step_distance = 0.5"},
      {[](ExploreOptions& b) { b.step_turn = Deg2Rad(45); }, "explore.step_turn = 0.785"},
      {[](ExploreOptions& b) { b.grid.resolution = 0; }, "explore.grid.resolution = 0"},
      {[](ExploreOptions& b) { b.max_lookahead = 0.1; }, "explore.max_lookahead = 0.1"},
      {[](ExploreOptions& b) { b.turn_weight = -1; }, "explore.turn_weight = -1"},
      {[](ExploreOptions& b) { b.recent_min_count = 0; }, "explore.recent_min_count = 0"},
      {[](ExploreOptions& b) { b.recent_pass_beyond = -1; }, "explore.recent_pass_beyond = -1"},
      {[](ExploreOptions& b) { b.recent_pass_ratio = -1; }, "explore.recent_pass_ratio = -1"},
      {[](ExploreOptions& b) { b.planner.safety_margin = -0.1; },
       "explore.planner.safety_margin = -0.1"},
  };
  for (const Bad& c : cases) {
    ExploreOptions bad;
    c.set(bad);
    try {
      Explorer e2(sim, bad);
      ADD_FAILURE() << "no throw for " << c.message;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  // A negative robot radius: the scenario and the scorer refuse it.
  Scenario s = Small(false);
  s.robot_radius = -0.2;
  try {
    Simulation bad_sim(s, TwoRooms());
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.radius"), std::string::npos) << e.what();
  }
  try {
    CoverageScorer bad_scorer(TwoRooms(), {1.0, 1.0, 0.0}, -0.2);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot radius -0.2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ceilsim
