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
#include "l_room.h"
#include "loop_fixtures.h"
#include "test_worlds.h"

namespace ceilsim {
namespace {

using relocalization::Place;

Scenario IcpQuiet(const char* world) { return relocalization::IcpQuiet(world, {1.5, 1.5, 0.0}); }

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

// Both rooms mapped with noise-free odometry (the report's map: one frame makes points) from
// the same six places in each, eight views of 45 deg at each place.
std::vector<Eigen::Vector3d> MapTheTwins(Simulation& sim) {
  for (const double east : {0.0, 4.1})
    for (const PlanarPose& p :
         {PlanarPose{1.0, 0.5, 0}, PlanarPose{0.6, 2.5, 0}, PlanarPose{2.5, 2.0, 0},
          PlanarPose{2.6, 0.6, 0}, PlanarPose{3.6, 1.0, 0}, PlanarPose{2.0, 2.8, 0}}) {
      Place(sim, {p.x + east, p.y, p.yaw});
      for (int k = 0; k < 8; ++k) {
        sim.Measure();
        sim.Turn(kPi / 4);
      }
    }
  std::vector<Eigen::Vector3d> pts;
  for (const MapPoint& p : sim.map().Points()) pts.push_back(p.position);
  return pts;
}

Scenario OdometryQuiet() {
  Scenario s = IcpQuiet("twin rooms");
  s.localization.mode = LocalizationMode::kOdometry;
  s.map.method = MapMethod::kReport;
  return s;
}

relocalization::RelocalizerOptions SmallSearch() {
  relocalization::RelocalizerOptions o;
  o.initial_particles = 40000;
  o.particles = 5000;
  o.seed = 3;
  return o;
}

struct Search {
  std::vector<relocalization::RelocalizationStep> steps;
  bool found = false;
};

// At `where` (true pose), 10 frames turning 36 deg between them, as relocalize-bench does.
Search RunSearch(Simulation& sim, relocalization::Relocalizer& reloc, const PlanarPose& where) {
  sim.Kidnap(where);
  Search out;
  for (int f = 0; f < 10 && !reloc.found(); ++f) {
    OdometryReading odo;
    if (f > 0) {
      sim.Turn(Deg2Rad(36.0));
      odo.turn = Deg2Rad(36.0);
    }
    sim.Measure();
    out.steps.push_back(reloc.Update(sim.last_measurement(), odo));
  }
  out.found = reloc.found();
  return out;
}

class TwinRoomsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new Simulation(OdometryQuiet(), relocalization::TwinRooms());
    map_ = new std::vector<Eigen::Vector3d>(MapTheTwins(*sim_));
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete map_;
  }
  static Simulation* sim_;
  static std::vector<Eigen::Vector3d>* map_;
};
Simulation* TwinRoomsTest::sim_ = nullptr;
std::vector<Eigen::Vector3d>* TwinRoomsTest::map_ = nullptr;

TEST_F(TwinRoomsTest, WithoutABeliefTheTwinsAreNotToldApart) {
  relocalization::Relocalizer reloc(*map_, 0.6, 0.0, SmallSearch());
  reloc.Reset(3);
  const PlanarPose truth{2.8, 1.6, Deg2Rad(30.0)};
  const Search s = RunSearch(*sim_, reloc, truth);
  // Every frame: the best and the runner-up are the two rooms' images of one pose, 4.1 m
  // apart, scoring alike (every beam explained, none contradicted, in both): not unique.
  ASSERT_EQ(s.steps.size(), 10u);
  EXPECT_FALSE(s.found);
  for (size_t f = 2; f < s.steps.size(); ++f) {
    const relocalization::RelocalizationStep& st = s.steps[f];
    EXPECT_NE(st.status, relocalization::RelocalizationStatus::kFound);
    EXPECT_NEAR(std::abs(st.estimate.x - st.runner_up.x), 4.1, 0.2) << "frame " << f;
    EXPECT_NEAR(st.estimate.y, st.runner_up.y, 0.1) << "frame " << f;
    EXPECT_LT(Rad2Deg(std::abs(WrapAngle(st.estimate.yaw - st.runner_up.yaw))), 3.0);
    EXPECT_LT(st.best_score - st.runner_up_score, 0.05) << "frame " << f;
    EXPECT_FALSE(st.prior_held);
  }
}

TEST_F(TwinRoomsTest, TheBeliefTellsTheTwinsApart) {
  relocalization::Relocalizer reloc(*map_, 0.6, 0.0, SmallSearch());
  reloc.Reset(3);
  const PlanarPose truth{2.8, 1.6, Deg2Rad(30.0)};
  // The robot believes it is 0.5 m and 8 deg off the truth (in the west room). From frame 3
  // (min_frames) the belief's surroundings are scored: the truth's place, every beam
  // explained and none contradicted, so the twin (the search's best in frames 3-7) is not
  // taken; found at the first frame with 300 deg seen (frame 8), at the truth.
  reloc.SetPrior({truth.x + 0.4, truth.y - 0.3, truth.yaw + Deg2Rad(8.0)});
  const Search s = RunSearch(*sim_, reloc, truth);
  ASSERT_TRUE(s.found);
  ASSERT_EQ(s.steps.size(), 8u);
  for (size_t f = 2; f < s.steps.size(); ++f) {
    const relocalization::RelocalizationStep& st = s.steps[f];
    EXPECT_TRUE(st.near_prior_checked) << "frame " << f;
    EXPECT_TRUE(st.prior_held) << "frame " << f;
    EXPECT_EQ(st.near_prior_agreement.contradicted, 0u) << "frame " << f;
    EXPECT_LT(std::hypot(st.near_prior.x - truth.x, st.near_prior.y - truth.y), 0.05);
  }
  EXPECT_FALSE(s.steps[1].near_prior_checked);  // before min_frames
  const PlanarPose t = sim_->true_pose(), b = reloc.best();
  EXPECT_LT(std::hypot(b.x - t.x, b.y - t.y), 0.05);
  EXPECT_LT(Rad2Deg(std::abs(WrapAngle(b.yaw - t.yaw))), 1.0);
}

struct SlipOutcome {
  std::vector<RelocalizationEvent> events;
  double error = 0.0, yaw_error_deg = 0.0;
  LoopState state = LoopState::kTracking;
};

// Both rooms mapped with ICP tracking; at (2.8, 1.6, 30 deg) in the west room the estimate
// slips by (+0.4, +0.3 m, +15 deg) (a wheel slip: the robot is not told); then the loop.
SlipOutcome SlipInTheWestRoom(bool use_prior) {
  Simulation sim(IcpQuiet("twin rooms"), relocalization::TwinRooms());
  MapTheTwins(sim);
  Place(sim, {2.8, 1.6, Deg2Rad(30.0)});
  sim.Measure();
  RelocalizationLoopOptions o = Small();
  o.use_prior = use_prior;
  RelocalizationLoop loop(o);
  EXPECT_EQ(loop.Observe(sim), LoopState::kTracking);
  sim.InjectOdometryError(0.9, 0.4, Deg2Rad(15.0));
  sim.Step(Motion{Motion::Kind::kMeasure, 0, {}});
  loop.AfterStep(sim);
  for (int k = 0; k < 3 && loop.state() == LoopState::kTracking; ++k) {
    sim.Step(Motion{Motion::Kind::kMeasure, 0, {}});
    loop.AfterStep(sim);
  }
  SlipOutcome out;
  out.events = loop.events();
  out.error = PositionError(sim);
  out.yaw_error_deg = YawErrorDeg(sim);
  out.state = loop.state();
  return out;
}

TEST(TwinRoomsLoopTest, ASlipIsRelocalizedInTheRightRoom) {
  // The first frame after the slip: 89 % of its 38 beams cross mapped walls at the estimate:
  // lost at once. The search starts from the belief (0.98 m, 15 deg off the truth, within
  // prior_radius 1.5 m and prior_turn 30 deg): the truth's surroundings explain every scan and
  // contradict none, so the twin room, 4.1 m east, which explains them as well, is never
  // taken; found when the view reaches 300 deg (8 frames: 65 deg + 7 x 36 deg).
  const SlipOutcome with = SlipInTheWestRoom(true);
  ASSERT_EQ(with.events.size(), 1u);
  EXPECT_NE(with.events[0].cause.find("scan contradicts the map"), std::string::npos)
      << with.events[0].cause;
  EXPECT_TRUE(with.events[0].found);
  EXPECT_EQ(with.events[0].frames, 8);
  EXPECT_EQ(with.state, LoopState::kTracking);
  EXPECT_LT(with.error, 0.05);
  EXPECT_LT(with.yaw_error_deg, 1.0);
  // Without the belief the scans fit both rooms alike (the search's best and runner-up score
  // the same: TwinRoomsTest above): no search of the three finds a unique place, the loop
  // gives up after 3 x 20 frames with the estimate where the slip left it.
  const SlipOutcome without = SlipInTheWestRoom(false);
  ASSERT_EQ(without.events.size(), 1u);
  EXPECT_FALSE(without.events[0].found);
  EXPECT_EQ(without.events[0].frames, 60);
  EXPECT_EQ(without.state, LoopState::kGaveUp);
  EXPECT_GT(without.error, 0.9);
}

TEST(DeadReckoningTest, ItsUncertaintyGrowsUntilTheRobotLooksAround) {
  // Registration range 0.5 m at (3.0, 2.0) in the L-room: nothing within it (the pillar's
  // corner is 0.85 m away, the floor enters the view 1.45 m out), so no frame registers and
  // the robot dead-reckons. Turns of 60 deg in place: by its own odometry belief (2 deg per
  // radian turned) the yaw sigma after n turns is 0.0349066 x 1.0472 x sqrt(n) rad =
  // 2.0944 deg x sqrt(n): 9.82 deg after 22 turns, 10.04 deg after 23, beyond the 10 deg bound.
  // Odometry-only localization never searches on its own (only when told lost).
  for (const LocalizationMode mode : {LocalizationMode::kIcp, LocalizationMode::kOdometry}) {
    Scenario s = IcpQuiet("L-room");
    s.localization.mode = mode;
    s.localization.max_range = 0.5;
    Simulation sim(s, relocalization::LRoom());
    Place(sim, {3.0, 2.0, 0.0});
    sim.Measure();
    RelocalizationLoop loop(Small());
    ASSERT_EQ(loop.Observe(sim), LoopState::kTracking);
    for (int k = 1; k <= 30; ++k) {
      sim.Step(Motion{Motion::Kind::kTurn, kPi / 3, {}});
      const LoopState state = loop.Observe(sim);
      if (mode == LocalizationMode::kOdometry) {
        ASSERT_EQ(state, LoopState::kTracking) << "turn " << k;
        EXPECT_EQ(loop.dead_reckoning_sigma_yaw(), 0.0);
        continue;
      }
      if (k < 23) {
        ASSERT_EQ(state, LoopState::kTracking) << "turn " << k;
        EXPECT_NEAR(Rad2Deg(loop.dead_reckoning_sigma_yaw()), 2.0944 * std::sqrt(double(k)), 1e-3)
            << "turn " << k;
        EXPECT_EQ(loop.dead_reckoning_sigma_m(), 0.0);
        continue;
      }
      ASSERT_EQ(state, LoopState::kLost) << "turn " << k;
      ASSERT_EQ(loop.events().size(), 1u);
      EXPECT_EQ(loop.events()[0].cause.rfind(
                    "dead reckoning too uncertain: 0.00 m, 10.0 deg (1 sigma) over 0.0 m", 0),
                0u)
          << loop.events()[0].cause;
      break;
    }
    if (mode == LocalizationMode::kOdometry) {
      EXPECT_TRUE(loop.events().empty());
    }
  }
}

}  // namespace
}  // namespace ceilsim
