// Localization in open and in repetitive space (issue 13): a view with nothing in the map to
// register against is dead reckoning, not a lost robot (a kidnap is still detected); and two
// identical rooms are not told apart by their scans alone, only by the robot's own belief.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ceilsim/mapping/point_map.h"
#include "ceilsim/relocalization/relocalizer.h"
#include "ceilsim/sim/relocalization_loop.h"
#include "ceilsim/sim/simulation.h"
#include "test_worlds.h"

namespace ceilsim {
namespace {

Scenario IcpQuiet(const char* world) {
  Scenario s = DefaultScenario();
  s.world = world;
  s.tour = false;
  s.camera.intrinsics.width = 160;
  s.camera.intrinsics.height = 120;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kIcp;
  s.start = {1.5, 1.5, 0.0};
  return s;
}

// Kidnap plus the same error on the estimate: the robot is placed, and knows it (mapping).
void Place(Simulation& sim, const PlanarPose& p) {
  sim.Kidnap(p);
  const PlanarPose e = sim.robot().Estimate();
  sim.InjectOdometryError(p.x - e.x, p.y - e.y, WrapAngle(p.yaw - e.yaw));
}

RelocalizationLoopOptions Small() {
  RelocalizationLoopOptions o;
  o.relocalizer.initial_particles = 40000;
  o.relocalizer.particles = 5000;
  o.relocalizer.seed = 5;
  return o;
}

double PositionError(const Simulation& sim) {
  const PlanarPose t = sim.true_pose(), e = sim.robot().Estimate();
  return std::hypot(e.x - t.x, e.y - t.y);
}
double YawErrorDeg(const Simulation& sim) {
  return Rad2Deg(std::abs(WrapAngle(sim.robot().Estimate().yaw - sim.true_pose().yaw)));
}

// The hall's south-west corner mapped from (1.5, 1.5), looking west to south (180..270 deg).
void MapTheCorner(Simulation& sim) {
  Place(sim, {1.5, 1.5, kPi});
  for (int k = 0; k < 4; ++k) {
    sim.Measure();
    sim.Measure();
    sim.Turn(kPi / 6);
  }
  Place(sim, {1.5, 1.5, kPi + kPi / 4});
  sim.Measure();
}

TEST(NothingToRegisterTest, FacingTheOpenHallIsDeadReckoningNotLost) {
  // From the mapped corner the robot turns by 60 deg five times: 285, 345, 45, 105, 165 deg.
  // The three middle views see the floor ahead (never mapped) and the hall's far walls (east,
  // north: unmapped, 7.6-8 m away) or nothing in the band: ICP fitness 0.03, 0.06, 0.02,
  // refused by the localizer, three bad registrations in a row, which the detector alone
  // calls a collapse (and did: lost). Their scans at the estimate end far from anything
  // mapped (<= 10 % of the beams within 1 m of a mapped wall, or < 20 beams): nothing to
  // register against. Odometry is exact here: dead reckoning keeps the pose.
  Simulation sim(IcpQuiet("open hall"), relocalization::OpenHall());
  MapTheCorner(sim);
  RelocalizationLoop loop(Small());
  ASSERT_EQ(loop.Observe(sim), LoopState::kTracking);
  int bad = 0, most_bad = 0;
  for (int k = 0; k < 5; ++k) {
    sim.Step(Motion{Motion::Kind::kTurn, kPi / 3, {}});
    const LocalizationReport& l = sim.frames().back().localization;
    bad = relocalization::JudgeRegistration(l.fitness, l.rmse, {}).bad_frame ? bad + 1 : 0;
    most_bad = std::max(most_bad, bad);
    if (k >= 1 && k <= 3) {
      EXPECT_LT(l.fitness, 0.1) << "frame " << k;
      EXPECT_FALSE(l.accepted) << "frame " << k;
    }
    ASSERT_EQ(loop.AfterStep(sim), 0) << "frame " << k << ": " << loop.events().back().cause;
    if (k >= 1 && k <= 3) {
      EXPECT_EQ(loop.unsupported_frames(), k) << "frame " << k;
      EXPECT_EQ(loop.last_verdict().streak, 0) << "frame " << k;
      EXPECT_TRUE(loop.last_check().beams < 20 || loop.last_supported_share() <= 0.11)
          << "frame " << k << ": " << loop.last_check().beams << " beams, "
          << loop.last_supported_share();
      EXPECT_EQ(loop.last_check().contradicted, 0u) << "frame " << k;
    }
  }
  EXPECT_EQ(most_bad, 3);  // what made the detector alone say "lost"
  EXPECT_EQ(loop.checks(), 3);
  EXPECT_EQ(loop.unsupported_frames(), 3);
  EXPECT_TRUE(loop.events().empty());
  // The refused frames keep the odometry; the accepted first and last views of the walls
  // leave 0.19 deg (measured).
  EXPECT_LT(PositionError(sim), 0.01) << PositionError(sim);
  EXPECT_LT(YawErrorDeg(sim), 0.3);
}

TEST(NothingToRegisterTest, AKidnapInTheHallIsStillDetected) {
  // Carried 2.1 m along the diagonal, still facing the corner: the corner walls are 1.5 m
  // farther than the map has them at the estimate, so the beams cross them (free space where
  // the map has walls): lost on the first frame.
  Simulation sim(IcpQuiet("open hall"), relocalization::OpenHall());
  MapTheCorner(sim);
  RelocalizationLoop loop(Small());
  ASSERT_EQ(loop.Observe(sim), LoopState::kTracking);
  sim.Kidnap({3.0, 3.0, kPi + kPi / 4});
  sim.Step(Motion{Motion::Kind::kMeasure, 0, {}});
  EXPECT_EQ(loop.Observe(sim), LoopState::kLost);
  ASSERT_EQ(loop.events().size(), 1u);
  EXPECT_NE(loop.events()[0].cause.find("scan contradicts the map"), std::string::npos)
      << loop.events()[0].cause;
  EXPECT_GE(loop.last_check().contradicted_share(), 0.5) << loop.events()[0].cause;
  EXPECT_EQ(loop.unsupported_frames(), 0);
}

}  // namespace
}  // namespace ceilsim
