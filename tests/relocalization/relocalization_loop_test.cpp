// Being lost in the simulation loop (RelocalizationLoop): the L-room mapped with ICP tracking,
// then a kidnap the robot is not told about (the registration collapses, the loop notices and
// relocalizes), a kidnap it is told about, and plain tracking that must not look lost.
#include "ceilsim/sim/relocalization_loop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/mapping/point_map.h"
#include "l_room.h"
#include "loop_fixtures.h"

namespace ceilsim {
namespace {

using relocalization::Place;

Scenario IcpQuiet() { return relocalization::IcpQuiet("L-room", {1.0, 1.0, 0.0}); }

void MapTheRoom(Simulation& sim) {
  for (const PlanarPose& p :
       {PlanarPose{1.0, 1.0, 0}, PlanarPose{1.0, 3.2, 0}, PlanarPose{3.0, 2.5, 0},
        PlanarPose{3.2, 0.6, 0}, PlanarPose{5.2, 1.4, 0}, PlanarPose{3.6, 3.5, 0}}) {
    Place(sim, p);
    for (int k = 0; k < 8; ++k) {
      sim.Measure();
      sim.Turn(kPi / 4);
    }
  }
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

class RelocalizationLoopTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ = std::make_unique<Simulation>(IcpQuiet(), relocalization::LRoom());
    MapTheRoom(*sim_);
    Place(*sim_, {1.5, 2.0, 0.0});
    sim_->Measure();
  }
  std::unique_ptr<Simulation> sim_;
};

TEST_F(RelocalizationLoopTest, TrackingIsNotLost) {
  RelocalizationLoop loop(Small());
  for (int k = 0; k < 12; ++k) {  // drives and turns the registration follows
    sim_->Step(k % 3 == 2 ? Motion{Motion::Kind::kTurn, Deg2Rad(20.0), {}}
                          : Motion{Motion::Kind::kDrive, 0.1, {}});
    ASSERT_EQ(loop.AfterStep(*sim_), 0) << "frame " << k << ": " << loop.last_verdict().reason;
    EXPECT_EQ(loop.state(), LoopState::kTracking);
  }
  EXPECT_TRUE(loop.events().empty());
  EXPECT_LT(PositionError(*sim_), 0.05);
}

TEST_F(RelocalizationLoopTest, AnUntoldKidnapIsDetectedAndRelocalized) {
  RelocalizationLoop loop(Small());
  ASSERT_EQ(loop.Observe(*sim_), LoopState::kTracking);  // it watched the last frame (a snapshot)
  const PlanarPose where{4.7, 1.0, Deg2Rad(100.0)};
  sim_->Kidnap(where);  // the robot is not told: its estimate stays at (1.5, 2.0)
  int measured = 0;
  while (loop.state() == LoopState::kTracking && measured < 4) {
    sim_->Step(Motion{Motion::Kind::kMeasure, 0, {}});
    loop.Observe(*sim_);
    ++measured;
  }
  // The first frame after the kidnap: ICP fitness 0.32 (a weak match, accepted), and at the
  // estimate 44 % of its beams cross walls of the map (24 of 52 measured): lost at once. The
  // detector's 3 bad frames in a row would not come: that frame is in the map, the next ones
  // match it (fitness 1.0).
  ASSERT_EQ(loop.state(), LoopState::kLost) << loop.last_verdict().reason;
  EXPECT_EQ(measured, 1);
  EXPECT_EQ(loop.checks(), 1);
  EXPECT_GE(loop.last_check().contradicted_share(), 0.3);
  ASSERT_EQ(loop.events().size(), 1u);
  EXPECT_NE(loop.events()[0].cause.find("scan contradicts the map"), std::string::npos)
      << loop.events()[0].cause;
  EXPECT_FALSE(loop.hypotheses().empty());  // what the environment panel draws
  int recovery = 0;
  while (loop.state() == LoopState::kLost && recovery < 40) {
    loop.Recover(*sim_);
    ++recovery;
  }
  ASSERT_EQ(loop.state(), LoopState::kTracking);
  EXPECT_TRUE(loop.events()[0].found);
  EXPECT_LT(PositionError(*sim_), 0.1);
  EXPECT_LT(YawErrorDeg(*sim_), 3.0);
  // Tracking goes on from the found pose.
  sim_->Step(Motion{Motion::Kind::kDrive, 0.1, {}});
  EXPECT_EQ(loop.AfterStep(*sim_), 0);
  EXPECT_LT(PositionError(*sim_), 0.1);
}

TEST_F(RelocalizationLoopTest, ToldLostItSearchesAtOnce) {
  RelocalizationLoop loop(Small());
  ASSERT_EQ(loop.Observe(*sim_), LoopState::kTracking);
  sim_->Kidnap({0.8, 3.5, Deg2Rad(-30.0)});
  sim_->TellLost();
  sim_->Step(Motion{Motion::Kind::kMeasure, 0, {}});
  EXPECT_EQ(loop.Observe(*sim_), LoopState::kLost);
  ASSERT_EQ(loop.events().size(), 1u);
  EXPECT_EQ(loop.events()[0].cause, "told lost");
  // The search pauses mapping: its frames (poses not yet trusted) add nothing to the map.
  EXPECT_TRUE(sim_->mapping_paused());
  const size_t points_before = sim_->map().NumPoints();
  const int frames = loop.AfterStep(*sim_);
  EXPECT_GT(frames, 0);
  EXPECT_EQ(sim_->map().NumPoints(), points_before);
  EXPECT_FALSE(sim_->mapping_paused());  // found: the next frame maps again
  EXPECT_EQ(loop.state(), LoopState::kTracking);
  EXPECT_FALSE(sim_->lost());
  EXPECT_LT(PositionError(*sim_), 0.1);
  EXPECT_LT(YawErrorDeg(*sim_), 3.0);
  EXPECT_EQ(loop.events()[0].frames, frames + 1);  // the frame it was told at, then the turns
}

TEST(RelocalizationLoopUnmappedTest, EnteringUnmappedSpaceIsNotLost) {
  // Only the west end is mapped, looking west (yaw 90..270 deg from x = 1.0); then the robot
  // turns east and drives into space its map has never seen: ICP fitness drops (suspect
  // frames are checked), but no ray crosses a mapped wall, so it is not lost.
  Simulation sim(IcpQuiet(), relocalization::LRoom());
  for (const PlanarPose& p : {PlanarPose{1.0, 1.0, kPi / 2}, PlanarPose{1.0, 3.2, kPi / 2}}) {
    Place(sim, p);
    for (int k = 0; k < 5; ++k) {
      sim.Measure();
      sim.Turn(kPi / 4);
    }
  }
  Place(sim, {1.0, 2.0, kPi});
  sim.Measure();
  RelocalizationLoop loop(Small());
  ASSERT_EQ(loop.Observe(sim), LoopState::kTracking);
  for (int k = 0; k < 6; ++k) {  // 180 deg to face east
    sim.Step(Motion{Motion::Kind::kTurn, kPi / 6, {}});
    ASSERT_EQ(loop.AfterStep(sim), 0) << "turn " << k << ": " << loop.events().back().cause;
  }
  for (int k = 0; k < 20; ++k) {  // 2 m east along y = 2, north of the pillar
    sim.Step(Motion{Motion::Kind::kDrive, 0.1, {}});
    ASSERT_EQ(loop.AfterStep(sim), 0) << "drive " << k << ": " << loop.events().back().cause;
  }
  EXPECT_TRUE(loop.events().empty());
  EXPECT_GE(loop.checks(), 1);  // the first views east were weak matches
  EXPECT_LT(PositionError(sim), 0.05);
}

TEST(RelocalizationLoopUnmappedTest, FramesWithTooFewPointsInRangeAreNotCollapsedRegistrations) {
  // Registration range 1 m (localization.max_range): at (0.6, 2.0) facing west the wall is 0.5 m
  // away and its frame registers; facing east the nearest wall in view is 3.5 m away and the
  // floor enters the 45 deg tall view only 1.45 m out (sensor 0.6 m high, level), so no point is
  // within 1 m: "too few points within 1 m to register", reported as attempted with fitness 0.
  // Such frames say nothing about being lost: 5 in a row are not 3 collapsed registrations.
  Scenario s = IcpQuiet();
  s.localization.max_range = 1.0;
  Simulation sim(s, relocalization::LRoom());
  Place(sim, {0.6, 2.0, kPi});
  sim.Measure();
  sim.Measure();  // the first frame built the target; this one registers against it
  ASSERT_TRUE(sim.frames().back().localization.attempted);
  ASSERT_GT(sim.frames().back().localization.fitness, 0.9);
  RelocalizationLoop loop(Small());
  ASSERT_EQ(loop.Observe(sim), LoopState::kTracking);
  sim.Step(Motion{Motion::Kind::kTurn, kPi, {}});  // face east
  for (int k = 0; k < 5; ++k) {
    if (k > 0) sim.Step(Motion{Motion::Kind::kMeasure, 0, {}});
    const LocalizationReport& l = sim.frames().back().localization;
    ASSERT_TRUE(l.attempted);
    EXPECT_EQ(l.fitness, 0.0);
    EXPECT_EQ(l.message.rfind("too few points within", 0), 0u) << l.message;
    ASSERT_EQ(loop.AfterStep(sim), 0) << "frame " << k << ": " << loop.events().back().cause;
  }
  EXPECT_TRUE(loop.events().empty());
  EXPECT_EQ(loop.last_verdict().streak, 0);
  EXPECT_EQ(loop.checks(), 0);  // not suspect either: nothing was registered to judge
}

TEST(RelocalizationLoopOptionsTest, BadValuesNameTheField) {
  auto message = [](RelocalizationLoopOptions o) -> std::string {
    try {
      RelocalizationLoop loop(o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  RelocalizationLoopOptions o;
  o.recovery_turn = -0.1;
  EXPECT_NE(message(o).find("relocalization_loop.recovery_turn = -5.7"), std::string::npos)
      << message(o);
  o = {};
  o.max_frames = 0;
  EXPECT_NE(message(o).find("relocalization_loop.max_frames = 0"), std::string::npos);
  o = {};
  o.max_searches = -2;
  EXPECT_NE(message(o).find("relocalization_loop.max_searches = -2"), std::string::npos);
  o = {};
  o.relocalizer.robot_radius = -0.2;
  EXPECT_NE(message(o).find("robot_radius"), std::string::npos) << message(o);
  o = {};
  o.detector.frames = 0;
  EXPECT_NE(message(o).find("relocalization.lost.frames = 0"), std::string::npos);
  o = {};
  o.max_contradicted = 0.0;
  EXPECT_NE(message(o).find("relocalization_loop.max_contradicted = 0"), std::string::npos);
  o = {};
  o.suspect_fitness = 1.5;
  EXPECT_NE(message(o).find("relocalization_loop.suspect_fitness = 1.5"), std::string::npos);
  o = {};
  o.snapshot_every = 0;
  EXPECT_NE(message(o).find("relocalization_loop.snapshot_every = 0"), std::string::npos);
  o = {};
  o.check_beams = 2;
  EXPECT_NE(message(o).find("relocalization_loop.check_beams = 2"), std::string::npos);
  o = {};
  o.support_distance = 0.0;
  EXPECT_NE(message(o).find("relocalization_loop.support_distance = 0"), std::string::npos);
  o = {};
  o.min_supported = 1.5;
  EXPECT_NE(message(o).find("relocalization_loop.min_supported = 1.5"), std::string::npos);
  o = {};
  o.min_check_beams = 0;
  EXPECT_NE(message(o).find("relocalization_loop.min_check_beams = 0"), std::string::npos);
  o = {};
  o.max_dead_reckoning_m = -0.5;
  EXPECT_NE(message(o).find("relocalization_loop.max_dead_reckoning_m = -0.5"), std::string::npos);
  o = {};
  o.max_dead_reckoning_yaw = 4.0;
  EXPECT_NE(message(o).find("relocalization_loop.max_dead_reckoning_yaw = 229"), std::string::npos)
      << message(o);
  o = {};
  o.relocalizer.prior_radius = -1.0;
  EXPECT_NE(message(o).find("relocalization.prior_radius = -1"), std::string::npos) << message(o);
}

}  // namespace
}  // namespace ceilsim
