#pragma once
// Shared by the relocalization-loop tests: a noiseless ICP scenario on a small world built in
// code, and placing the robot where the test wants it (a kidnap plus the same error on the
// estimate, so the robot knows where it is: it maps from there).
#include "ceilsim/core/pose.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim::relocalization {

// 160 x 120 camera, no sensor or odometry noise, ICP tracking, no tour.
inline Scenario IcpQuiet(const char* world, const PlanarPose& start) {
  Scenario s = DefaultScenario();
  s.world = world;
  s.tour = false;
  s.camera.intrinsics.width = 160;
  s.camera.intrinsics.height = 120;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kIcp;
  s.start = start;
  return s;
}

inline void Place(Simulation& sim, const PlanarPose& p) {
  sim.Kidnap(p);
  const PlanarPose e = sim.robot().Estimate();
  sim.InjectOdometryError(p.x - e.x, p.y - e.y, WrapAngle(p.yaw - e.yaw));
}

}  // namespace ceilsim::relocalization
