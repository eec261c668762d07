// Lost while exploring (issue 13 item 3, docs/navigation.md "Lost while exploring"): the
// explorer judges every frame with a RelocalizationLoop; a kidnap or an odometry fault in the
// middle of an exploration is detected on the next frame, the robot stops and turns in place
// until it has relocalized against its own map, and exploration goes on from the found pose.
//
// The world is the relocalization tests' L-room (tests/relocalization/l_room.h): 6 x 4 m inside,
// the north-east block x >= 4.1, y >= 2.6 cut out, a 0.4 m pillar at (2.2, 1.2). Sensor and
// odometry without noise, ICP tracking, 160 x 120 camera (the relocalizer's scan has 60 beams
// from it). The robot starts at (1.0, 1.0) facing east.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "../relocalization/l_room.h"
#include "ceilsim/core/error.h"
#include "ceilsim/explore/exploration_run.h"
#include "ceilsim/explore/explorer.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {
namespace {

Scenario Quiet() {
  Scenario s = DefaultScenario();
  s.world = "L-room";
  s.tour = false;
  s.camera.intrinsics.width = 160;
  s.camera.intrinsics.height = 120;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kIcp;
  s.start = {1.0, 1.0, 0.0};
  return s;
}

ExploreOptions Options(bool relocalize) {
  ExploreOptions o;
  o.relocalize = relocalize;
  o.relocalization.relocalizer.initial_particles = 40000;  // as relocalization_loop_test
  o.relocalization.relocalizer.particles = 5000;
  o.relocalization.relocalizer.seed = 5;
  o.max_steps = 1500;
  return o;
}

// Runs the explorer to the end; before step `at` (after `at` steps) `fault` hits the robot.
ExploreResult ExploreWithFault(Simulation& sim, bool relocalize, int at,
                               const std::function<void(Simulation&)>& fault) {
  int calls = 0;
  return RunExploration(sim, Options(relocalize), 10, {}, {}, [&] {
    if (fault && calls++ == at) fault(sim);
    return false;
  });
}

// The step the fault hits: after the first spin (36 steps of 10 deg at the start) and 64 more
// towards the first frontiers, the robot at (2.74, 1.83) (of about 150 steps without a fault).
// By then the map holds the room's west and middle; the east end of the south arm (x > 4.4) is
// still to be explored. (At step 60, the map made of the first spin only, a kidnap to (2.8,
// 2.8) was detected but never relocalized: 80 % of the 360 deg view explained at the truth,
// below the relocalizer's 90 %, and the filter's weight on a wrong place.)
constexpr int kFaultStep = 100;
// The kidnap's destination: free (0.9 m from the west and north walls), its 360 deg view over
// the mapped west and middle, facing south-east.
const PlanarPose kKidnap{1.0, 3.2, Deg2Rad(-45.0)};

void Kidnap(Simulation& sim) { sim.Kidnap(kKidnap); }
// An odometry fault: the estimate jumps 0.5 m east, 0.3 m north and 25 deg left, the true pose
// stays (a wheel slip the robot does not notice).
void Slip(Simulation& sim) { sim.InjectOdometryError(0.5, 0.3, Deg2Rad(25.0)); }

void ExpectRecovered(const ExploreResult& r, const char* what) {
  SCOPED_TRACE(what);
  for (const ExploreResult::Lost& l : r.lost_log)
    std::printf(
        "%s: lost at step %d (%s, error %.3f m), %s after %d frames: error %.4f m %.2f deg; "
        "coverage %.4f, %d steps, final error %.4f m, worst %.3f m\n",
        what, l.episode.step, l.episode.cause.c_str(), l.error_at_lost_m,
        l.episode.found ? "found" : "NOT found", l.episode.frames, l.error_after_m,
        l.yaw_error_after_deg, r.coverage, r.steps, r.final_position_error_m,
        r.worst_position_error_m);
  ASSERT_EQ(r.lost_episodes(), 1);
  const ExploreResult::Lost& l = r.lost_log[0];
  // Detected on the first frame after the fault: the scan at the wrong estimate crosses the map's
  // walls (the registration's fitness fell below 0.5, so the frame was checked).
  EXPECT_EQ(l.episode.step, kFaultStep) << l.episode.cause;
  EXPECT_NE(l.episode.cause.find("scan contradicts the map"), std::string::npos) << l.episode.cause;
  EXPECT_GT(l.error_at_lost_m, 0.5);
  ASSERT_TRUE(l.episode.found) << l.episode.cause << "; " << l.episode.frames << " frames, stop "
                               << r.stop_reason << " at step " << r.steps;
  // Within 10 recovery frames (turns of 36 deg; the search needs >= 3 frames and 300 deg seen),
  // to the true pose within 0.1 m and 3 deg.
  EXPECT_GE(l.episode.frames, 3);
  EXPECT_LE(l.episode.frames, 10);
  // The frame that made it lost is the search's first; each further one is a step (a turn).
  EXPECT_EQ(l.episode.found_step - l.episode.step, l.episode.frames);
  EXPECT_LT(l.error_after_m, 0.1);
  EXPECT_LT(l.yaw_error_after_deg, 3.0);
  // And exploration went on from there to the end, on a grid without the lost frames.
  EXPECT_EQ(r.stop_reason, "no reachable frontier");
  EXPECT_GE(r.coverage, 0.95);
  EXPECT_EQ(r.bumps, 0);
  EXPECT_LT(r.final_position_error_m, 0.05);
  EXPECT_EQ(r.motions.relocalize, l.episode.frames - 1);
}

TEST(ExploreLostTest, WithoutAFaultNeverLost) {
  Simulation sim(Quiet(), relocalization::LRoom());
  const ExploreResult r = ExploreWithFault(sim, true, -1, {});
  EXPECT_EQ(r.lost_episodes(), 0);
  EXPECT_EQ(r.motions.relocalize, 0);
  EXPECT_EQ(r.stop_reason, "no reachable frontier");
  EXPECT_GE(r.coverage, 0.95);
  EXPECT_EQ(r.bumps, 0);
  EXPECT_LT(r.worst_position_error_m, 0.05);
}

TEST(ExploreLostTest, AKidnapIsDetectedRelocalizedAndExplorationGoesOn) {
  Simulation sim(Quiet(), relocalization::LRoom());
  ExpectRecovered(ExploreWithFault(sim, true, kFaultStep, Kidnap), "kidnap");
}

TEST(ExploreLostTest, AnOdometryFaultIsDetectedAndRelocalized) {
  Simulation sim(Quiet(), relocalization::LRoom());
  ExpectRecovered(ExploreWithFault(sim, true, kFaultStep, Slip), "slip");
}

TEST(ExploreLostTest, WithoutRelocalizationTheKidnapStaysUncorrected) {
  // The same kidnap with relocalize off: nothing notices, and the estimate ends as far off as the
  // kidnap put it (2.5 m from where the robot believed it was) or worse.
  Simulation sim(Quiet(), relocalization::LRoom());
  const ExploreResult r = ExploreWithFault(sim, false, kFaultStep, Kidnap);
  std::printf("kidnap, relocalize off: coverage %.4f, %d steps, %d bumps, final error %.3f m, %s\n",
              r.coverage, r.steps, r.bumps, r.final_position_error_m, r.stop_reason.c_str());
  EXPECT_EQ(r.lost_episodes(), 0);
  EXPECT_GT(r.final_position_error_m, 0.5);
}

TEST(ExploreLostTest, BadRelocalizationOptionsNameTheirField) {
  Simulation sim(Quiet(), relocalization::LRoom());
  ExploreOptions o = Options(true);
  o.relocalization.max_frames = 0;
  try {
    Explorer ex(sim, o);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("relocalization_loop.max_frames = 0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ceilsim
