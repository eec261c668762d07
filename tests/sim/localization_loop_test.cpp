// ICP in the simulation loop on a hand-sized world: a 5 m box with a 0.5 m pillar in a known
// corner, driven round a 1.5 m square with default odometry noise and a noise-free sensor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ceilsim/sim/simulation.h"

namespace ceilsim {
namespace {

// 200 x 200 cells of 0.025 m: walls all round, and a pillar x, y in [3.5, 4.0).
World BoxWithPillar() {
  World w;
  w.cols = w.rows = 200;
  w.scale = 0.025;
  w.wall.assign(200 * 200, 0);
  for (int i = 0; i < 200; ++i) {
    w.wall[i] = w.wall[199 * 200 + i] = 1;
    w.wall[i * 200] = w.wall[i * 200 + 199] = 1;
  }
  for (int iy = 140; iy < 160; ++iy)
    for (int ix = 140; ix < 160; ++ix) w.wall[iy * 200 + ix] = 1;
  w.source = "box with pillar";
  w.Finalize();
  return w;
}

Scenario Loop(LocalizationMode mode) {
  Scenario s = DefaultScenario();
  s.world = "box with pillar";
  s.tour = false;
  s.camera.intrinsics.width = 160;
  s.camera.intrinsics.height = 120;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise::Default(7);
  s.localization.mode = mode;
  s.start = {1.5, 1.5, 0.0};
  return s;
}

// Drives a 1.5 m square anticlockwise (east, north, west, south) in 0.1 m steps, turning 90
// degrees in 10 degree steps at each corner; every view has a wall about 2 m ahead, and on
// most legs nothing else (the along-wall direction is then unobservable). Returns the worst
// planar position error of the estimate over all frames.
double WorstError(Simulation* sim) {
  sim->Measure();
  double worst = 0.0;
  auto check = [&] {
    const PlanarPose t = sim->true_pose(), e = sim->robot().Estimate();
    worst = std::max(worst, std::hypot(t.x - e.x, t.y - e.y));
  };
  for (int leg = 0; leg < 4; ++leg) {
    for (int i = 0; i < 15; ++i) {
      sim->Drive(0.1);
      sim->Measure();
      check();
    }
    for (int i = 0; i < 9; ++i) {
      sim->Turn(Deg2Rad(10.0));
      sim->Measure();
      check();
    }
  }
  return worst;
}

TEST(LocalizationLoop, IcpHoldsThePoseWhereOdometryDrifts) {
  Simulation odometry(Loop(LocalizationMode::kOdometry), BoxWithPillar());
  const double drift = WorstError(&odometry);
  Simulation icp(Loop(LocalizationMode::kIcp), BoxWithPillar());
  const double held = WorstError(&icp);
  // Odometry noise (5 % of distance, 2 deg/rad, 0.5 deg/m bias) over 6 m and 360 deg of turns
  // drifts 7.3 cm (seed 7). ICP against its own map: measured 1.7 cm with the defaults
  // (4.6 mm with max_surface_variation 0.05, which loses too many planes under Kinect noise).
  EXPECT_GT(drift, 0.05);
  EXPECT_LT(held, 0.025);
  size_t refused = 0, degenerate = 0;
  for (const FrameRecord& r : icp.frames()) {
    refused += r.localization.attempted && !r.localization.accepted;
    degenerate += r.localization.degenerate > 0;
  }
  EXPECT_EQ(refused, 0u);
  // Facing one wall, the along-wall direction is left to odometry in some frames.
  EXPECT_GT(degenerate, 10u);
}

TEST(LocalizationLoop, WithoutTheDegeneracyUpdateTheAlongWallDirectionSlides) {
  Scenario s = Loop(LocalizationMode::kIcp);
  s.localization.degeneracy_threshold = 0.0;
  s.localization.max_surface_variation = 0.0;
  Simulation icp(s, BoxWithPillar());
  EXPECT_GT(WorstError(&icp), 0.05);  // measured 0.22 m
}

}  // namespace
}  // namespace ceilsim
