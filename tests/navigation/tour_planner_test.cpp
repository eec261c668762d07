// The planned tour (docs/navigation.md "Planned tour"): on a hand-made 2-room plan it visits
// both rooms and returns to the start; bad starts are clear errors.
#include "ceilsim/explore/tour_planner.h"

#include <gtest/gtest.h>

#include "ceilsim/core/error.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {
namespace {

// 6 x 3 m inside two rooms: 0.05 m cells, 122 x 62, outer walls one cell; a wall at
// x in [3.0, 3.05) (column 60) with a 1 m door, y in [1.0, 2.0).
World TwoRooms() {
  World w;
  w.cols = 122;
  w.rows = 62;
  w.scale = 0.05;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const bool outer = ix == 0 || iy == 0 || ix == w.cols - 1 || iy == w.rows - 1;
      const bool middle = ix == 60 && !(iy >= 20 && iy < 40);
      w.wall[size_t(iy) * w.cols + ix] = outer || middle;
    }
  w.source = "two rooms";
  w.Finalize();
  return w;
}

TEST(TourPlannerTest, VisitsBothRoomsAndReturnsToTheStart) {
  const World w = TwoRooms();
  const PlanarPose start{1.0, 1.0, 0.3};
  TourOptions o;
  o.spacing = 3.0;  // the rooms' size (the default is 4 m)
  const PlannedTour t = PlanTour(w, start, 0.2, o);
  // Squares of 3 m from the origin: [0, 3) holds room A, [3, 6) room B and the door, [6, 9) only
  // the east wall's inner strip (not traversable): exactly two waypoints.
  ASSERT_EQ(t.waypoints.size(), 2u);
  // Each is the cell of largest clearance (capped at 0.2 + 0.4 + 0.05 m: many tie) nearest its
  // piece's centroid. Room A's traversable cells (centre more than 0.3 m from a wall square):
  // centres x 0.375 .. 2.675 (47), y 0.375 .. 2.725 (48), centroid (1.525, 1.55), pulled a
  // little east by the cells in front of the door; room B's x 3.375 .. 5.725, centroid (4.55,
  // 1.55), pulled a little west by the door.
  EXPECT_NEAR(t.waypoints[0].x, 1.55, 0.05);
  EXPECT_NEAR(t.waypoints[0].y, 1.55, 0.05);
  EXPECT_NEAR(t.waypoints[1].x, 4.5, 0.1);
  EXPECT_NEAR(t.waypoints[1].y, 1.55, 0.05);
  // Reachable: 47 x 48 + 48 x 48 cells of 0.0025 m^2 (5.64 + 5.76 m^2) and the passage through
  // the door and its bulges into both rooms (y centres 1.325 .. 1.675: 8 rows, ~13 columns).
  EXPECT_GT(t.reachable_m2, 5.64 + 5.76 + 8 * 13 * 0.0025 - 1e-9);
  EXPECT_LT(t.reachable_m2, 5.64 + 5.76 + 0.5);
  // Out to B's waypoint and back: at least 2 x the straight 3.5 m, well under twice the
  // 1.5 + 3 + 3.5 m of a path with detours.
  EXPECT_GT(t.length_m, 2 * 3.5);
  EXPECT_LT(t.length_m, 2 * 8.0);

  // Driven as `ceilsim run` drives motions (noise off): it ends where it started and passes
  // through both rooms, with no bump.
  Scenario s = DefaultScenario();
  s.world = "two rooms";
  s.tour = false;
  s.camera.intrinsics.width = 32;
  s.camera.intrinsics.height = 24;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kOdometry;
  s.start = start;
  s.motions = t.motions;
  Simulation sim(s, w);
  double min_x = 1e9, max_x = -1e9;
  while (sim.StepScript()) {
    min_x = std::min(min_x, sim.true_pose().x);
    max_x = std::max(max_x, sim.true_pose().x);
  }
  EXPECT_EQ(sim.bumps(), 0);
  EXPECT_LT(min_x, 1.6);
  EXPECT_GT(max_x, 4.4);  // in room B
  EXPECT_NEAR(sim.true_pose().x, start.x, 1e-9);
  EXPECT_NEAR(sim.true_pose().y, start.y, 1e-9);
  EXPECT_NEAR(WrapAngle(sim.true_pose().yaw - start.yaw), 0.0, 1e-9);
  EXPECT_NEAR(sim.distance_travelled(), t.length_m, 1e-6);
}

TEST(TourPlannerTest, AClosedRoomIsToured_AndBadStartsAreClearErrors) {
  // Room B closed (no door): the tour stays in room A, one waypoint.
  World closed = TwoRooms();
  for (int iy = 20; iy < 40; ++iy) closed.wall[size_t(iy) * closed.cols + 60] = 1;
  closed.Finalize();
  const PlannedTour t = PlanTour(closed, {1.0, 1.0, 0.0}, 0.2);
  EXPECT_EQ(t.waypoints.size(), 1u);
  EXPECT_NEAR(t.reachable_m2, 47 * 48 * 0.0025, 1e-9);  // room A, as above
  // Inside the wall, and 0.1 m from it (nearer than the radius): the message names the pose.
  try {
    PlanTour(closed, {3.02, 1.5, 0.0}, 0.2);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start 3.020, 1.500 m"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PlanTour(closed, {2.9, 1.5, 0.0}, 0.2), InputError);
  EXPECT_THROW(PlanTour(closed, {-5.0, 1.5, 0.0}, 0.2), InputError);
  TourOptions bad;
  bad.spacing = 0.1;
  try {
    PlanTour(closed, {1.0, 1.0, 0.0}, 0.2, bad);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tour.spacing = 0.1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ceilsim
