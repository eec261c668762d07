// ICP in the simulation loop on a hand-sized world: a 5 m box with a 0.5 m pillar in a known
// corner, driven round a 1.5 m square with default odometry noise and a noise-free sensor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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
  // The sensor does not quantise, so the robot does not smooth its range images (smoothing
  // noise-free 160 x 120 images rounds the pillar's corners: the ICP loop's worst error goes
  // from 1.1 cm to 3.1 cm with a 3 px radius).
  s.localization.smooth_radius_deg = 0.0;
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
  std::printf("odometry worst %.4f m, ICP worst %.4f m\n", drift, held);
  // Odometry noise (5 % of distance, 2 deg/rad, 0.5 deg/m bias) over 6 m and 360 deg of turns
  // drifts 7.3 cm (seed 7). ICP against its own map: measured 0.74 cm with the target update
  // lag of 2026-12-22 (0.83 cm with the defaults of 2026-12-21: 5 m range, normal check; 1.1 cm
  // before them, 1.7 cm with the fixed prior).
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

TEST(LocalizationLoop, IcpAgainstTheFusedMapRegistersButHoldsThePoseWorse) {
  // localization.icp_target: fused registers against the fused map's confirmed surfels near
  // the robot (SurfelTarget) instead of the voxel target. In this loop it registers nearly
  // every frame but holds the pose far worse than the voxel target (measured 7.1 cm worst, 2 of
  // 95 refused, against 0.74 cm and none): what docs/localization.md "ICP against the fused
  // map" reports, and why the voxel target stays the default.
  Scenario s = Loop(LocalizationMode::kIcp);
  s.localization.icp_target_fused = true;
  Simulation icp(s, BoxWithPillar());
  const double worst = WorstError(&icp);
  size_t refused = 0, attempted = 0;
  for (const FrameRecord& r : icp.frames()) {
    attempted += r.localization.attempted;
    refused += r.localization.attempted && !r.localization.accepted;
  }
  std::printf("fused-map target: worst %.4f m, %zu of %zu refused\n", worst, refused, attempted);
  EXPECT_GT(attempted, 90u);  // every frame once the map holds confirmed surfels
  EXPECT_LE(refused, 5u);
  Simulation voxel(Loop(LocalizationMode::kIcp), BoxWithPillar());
  EXPECT_GT(worst, 2.0 * WorstError(&voxel));
}

TEST(LocalizationLoop, WithoutMotionPriorOrDegeneracyUpdateTheAlongWallDirectionSlides) {
  // The fixed one-point prior, no degeneracy update, no crease test: facing one wall, weak and
  // biased constraints slide the pose along it.
  Scenario s = Loop(LocalizationMode::kIcp);
  s.localization.motion_prior = false;
  s.localization.calibrate_yaw_drift = false;
  s.localization.degeneracy_threshold = 0.0;
  s.localization.max_surface_variation = 0.0;
  Simulation icp(s, BoxWithPillar());
  const double worst = WorstError(&icp);
  std::printf("fixed prior, no degeneracy update: worst %.4f m\n", worst);
  EXPECT_GT(worst, 0.05);  // measured 0.064 m (0.22 m at 4 m range without the normal check)
}

TEST(LocalizationLoop, TheMotionPriorAloneHoldsTheAlongWallDirection) {
  // The propagated covariance gives the along-wall direction the odometry's weight and the
  // wall's normal the scan's, with no degeneracy threshold, crease test or drift calibration.
  Scenario s = Loop(LocalizationMode::kIcp);
  s.localization.calibrate_yaw_drift = false;
  s.localization.degeneracy_threshold = 0.0;
  s.localization.max_surface_variation = 0.0;
  Simulation icp(s, BoxWithPillar());
  const double worst = WorstError(&icp);
  std::printf("motion prior alone: worst %.4f m\n", worst);
  EXPECT_LT(worst, 0.02);  // measured 0.93 cm (1.2 cm at 4 m range without the normal check)
}

TEST(LocalizationLoop, TheRobotLearnsItsOdometrysYawDrift) {
  // The odometry turns 0.5 deg per metre driven too far (a fixed bias). The robot learns it
  // from ICP's yaw corrections on its 6 m of straight drives, shrunk by 2 m of prior
  // evidence: 0.5 x 6 / (6 + 2) = 0.375 deg/m if every correction were exact (0.365 measured).
  Simulation icp(Loop(LocalizationMode::kIcp), BoxWithPillar());
  WorstError(&icp);
  const double learned = Rad2Deg(icp.frames().back().localization.yaw_drift);
  std::printf("learned yaw drift %.4f deg/m\n", learned);
  EXPECT_NEAR(learned, 0.375, 0.05);
  // Without the bias there is nothing to learn.
  Scenario s = Loop(LocalizationMode::kIcp);
  s.odometry.yaw_bias_per_m = 0.0;
  Simulation unbiased(s, BoxWithPillar());
  WorstError(&unbiased);
  const double none = Rad2Deg(unbiased.frames().back().localization.yaw_drift);
  std::printf("learned yaw drift without bias %.4f deg/m\n", none);
  EXPECT_NEAR(none, 0.0, 0.05);
}

TEST(LocalizationLoop, RangeSmoothingOnAQuantisedSensor) {
  // The same loop (at 320 x 240) with Kinect-style disparity quantisation as the only sensor
  // noise: 1/z in steps, so walls seen at a slant come as terraces of constant depth that move
  // with the camera. Registration with and without the edge-aware smoothing (radius 3 px).
  // Measured 1.59 cm without and 2.06 cm with: in this box, with walls 1-3.5 m away, the
  // smoothing costs a little (it also rounds the pillar's corners), where on the default tour
  // it gains (docs/localization.md "Range smoothing"). Both stay within 2.5 cm.
  double worst[2];
  for (const int radius : {0, 3}) {
    Scenario s = Loop(LocalizationMode::kIcp);
    s.camera.noise.quantize = true;
    s.camera.intrinsics.width = 320;
    s.camera.intrinsics.height = 240;
    s.localization.smooth_radius_deg = radius ? 0.65 : 0.0;  // 3 px at 320 px
    Simulation sim(s, BoxWithPillar());
    worst[radius ? 1 : 0] = WorstError(&sim);
  }
  std::printf("quantised sensor: worst %.4f m unsmoothed, %.4f m smoothed\n", worst[0], worst[1]);
  EXPECT_LT(worst[0], 0.025);
  EXPECT_LT(worst[1], 0.025);
}

TEST(LocalizationLoop, PoseGraphClosesTheLoopAndMovesEarlierFrames) {
  // The same loop with the pose graph back end: keyframes every 0.3 m or 10 deg, loop
  // closures against the keyframes left more than 4 m of path ago (the square is 6 m round).
  Scenario s = Loop(LocalizationMode::kIcp);
  s.localization.pose_graph = true;
  Simulation sim(s, BoxWithPillar());
  const double worst_online = WorstError(&sim);
  std::printf("pose graph: %zu keyframes, %d loop closures, worst online %.4f m\n", sim.keyframes(),
              sim.loop_closures(), worst_online);
  EXPECT_GT(sim.keyframes(), 20u);
  EXPECT_LT(sim.keyframes(), sim.frames().size());
  EXPECT_GE(sim.loop_closures(), 1);
  // An optimization moved earlier frames: their latest estimate differs from what the robot
  // believed then, and the trajectory written out is the latest one.
  double moved = 0.0, worst_final = 0.0;
  for (const FrameRecord& r : sim.frames()) {
    moved = std::max(moved, (r.estimate.position - r.online.position).head<2>().norm());
    worst_final = std::max(worst_final, (r.estimate.position - r.truth.position).head<2>().norm());
  }
  std::printf("pose graph: largest move of a past frame %.4f m, worst final %.4f m\n", moved,
              worst_final);
  EXPECT_GT(moved, 1e-4);
  // Measured (chain edges from the front end, 2026-12-21): past frames moved up to 1.2 cm,
  // and the final trajectory's worst error is 1.5 cm against the online 0.83 cm (with local
  // edges: 2.3 / 1.1 cm): the back end does not improve on scan-to-map ICP here (nor on
  // the default tour, docs/localization.md "Pose graph and loop closure"), which is why it is
  // off by default. These bounds record that, so a change that makes it better or worse shows.
  EXPECT_LT(worst_final, 0.025);
  EXPECT_LT(worst_online, 0.025);
  const std::vector<StampedPose> est = sim.EstimatedTrajectory(), online = sim.OnlineTrajectory();
  ASSERT_EQ(est.size(), online.size());
  // The pose graph is off by default.
  EXPECT_FALSE(DefaultScenario().localization.pose_graph);
}

}  // namespace
}  // namespace ceilsim

namespace ceilsim {
namespace {

// The odometry gate (LocalizationSettings::max_correction_sigmas, docs/navigation.md
// "Registration against odometry"). Noise-free sensor and odometry, so the only correction a
// registration makes is the slip injected below, and the estimate is exact otherwise. The robot
// at (1.5, 1.5) first turns a full circle in place (36 x 10 deg), mapping the whole box, then
// faces east (the east wall 3.5 m ahead fixes x).
struct GateRun {
  Simulation sim;
  // yaw_ungated: the explorer's gate (ceilsim explore), whose yaw floor is half a turn.
  explicit GateRun(double sigmas, bool keeps_yaw = false, bool yaw_ungated = false)
      : sim(Gated(sigmas, keeps_yaw, yaw_ungated), BoxWithPillar()) {
    sim.Measure();
    for (int i = 0; i < 36; ++i) sim.Step({Motion::Kind::kTurn, Deg2Rad(10.0), {}});
  }
  static Scenario Gated(double sigmas, bool keeps_yaw, bool yaw_ungated) {
    Scenario s = Loop(LocalizationMode::kIcp);
    s.odometry = OdometryNoise{};
    s.localization.max_correction_sigmas = sigmas;
    s.localization.gate_keeps_yaw = keeps_yaw;
    if (yaw_ungated) s.localization.correction_floor_rad = kPi;
    return s;
  }
  double ErrorX() const { return sim.robot().Estimate().x - sim.true_pose().x; }
  double ErrorY() const { return sim.robot().Estimate().y - sim.true_pose().y; }
  double ErrorYawDeg() const {
    return Rad2Deg(WrapAngle(sim.robot().Estimate().yaw - sim.true_pose().yaw));
  }
  double Error() const {
    const PlanarPose t = sim.true_pose(), e = sim.robot().Estimate();
    return std::hypot(t.x - e.x, t.y - e.y);
  }
};

TEST(OdometryGateTest, OffTheScanCorrectsASlip) {
  GateRun g(0.0);
  ASSERT_LT(g.Error(), 0.002);
  g.sim.InjectOdometryError(0.08, 0.0, 0.0);
  const FrameRecord& f = g.sim.Measure();
  EXPECT_TRUE(f.localization.accepted) << f.localization.message;
  EXPECT_LT(g.Error(), 0.003);
}

TEST(OdometryGateTest, ACorrectionFarBeyondThePriorIsRefused) {
  GateRun g(3.0);
  ASSERT_LT(g.Error(), 0.002);  // the spin's small corrections pass (below the floors)
  const double before = g.ErrorX();
  g.sim.InjectOdometryError(0.08, 0.0, 0.0);
  const FrameRecord& f = g.sim.Measure();
  EXPECT_FALSE(f.localization.accepted);
  // "... moves the odometry prediction 0.078 m -0.00 deg, 17.3 sigma ...": the scan sees the
  // slip (to 2 mm: the target's planes lag) at many times the prior's few millimetres.
  const std::string& msg = f.localization.message;
  const size_t at = msg.find("moves the odometry prediction ");
  ASSERT_NE(at, std::string::npos) << msg;
  EXPECT_NEAR(std::stod(msg.substr(at + 30)), 0.08, 0.003) << msg;
  EXPECT_NEAR(g.ErrorX(), before + 0.08, 1e-9);  // odometry kept: exactly the slip
  // The refused frame entered the map at the odometry pose; the next frames agree with it (a
  // correction near 0, taken): the gate trusts odometry over a scan that contradicts it, so a
  // real slip stays (the lost detection's case, not this gate's).
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(g.sim.Measure().localization.accepted);
  EXPECT_NEAR(g.ErrorX(), before + 0.08, 0.005);
}

TEST(OdometryGateTest, CorrectionsWithinTheFloorsAlwaysPass) {
  GateRun g(3.0);
  g.sim.InjectOdometryError(0.012, 0.0, 0.0);  // < correction_floor_m (0.015), > 3 sigma
  const FrameRecord& f = g.sim.Measure();
  EXPECT_TRUE(f.localization.accepted) << f.localization.message;
  EXPECT_LT(g.Error(), 0.004);  // corrected (the target's planes lag by a few mm)
}

// A turn's yaw error with a position error beyond the gate (docs/navigation.md, "The gate and
// the yaw"; the corridor plan's doorway, steps 343-355): 3 deg and 3 cm, what an in-place turn
// with the odometry's 2 deg/rad and a scan that moved the position leave. The registration
// moves the position by ~3 cm at a prior of ~1 mm: refused. Before gate_keeps_yaw the yaw
// error went with it, and the refused frame entered the map at that yaw.
TEST(OdometryGateTest, RefusingThePositionKeptTheTurnsYawError) {
  GateRun g(3.0, false, true);
  ASSERT_LT(g.Error(), 0.002);
  const double x0 = g.ErrorX(), yaw0 = g.ErrorYawDeg();
  g.sim.InjectOdometryError(0.03, 0.0, Deg2Rad(3.0));
  const FrameRecord& f = g.sim.Measure();
  EXPECT_FALSE(f.localization.accepted) << f.localization.message;
  EXPECT_TRUE(f.localization.gated);
  EXPECT_NEAR(g.ErrorYawDeg(), yaw0 + 3.0, 1e-9);  // odometry kept whole
  EXPECT_NEAR(g.ErrorX(), x0 + 0.03, 1e-9);
  std::printf("gate, yaw not kept: correction %.4f m %.3f deg (%.1f sigma)\n",
              f.localization.correction_m, Rad2Deg(f.localization.correction_yaw),
              f.localization.correction_sigmas);
  // The correction the scan asked for takes back the yaw and the position (to the target's lag).
  EXPECT_NEAR(Rad2Deg(f.localization.correction_yaw), -3.0, 0.3);
  EXPECT_GT(f.localization.correction_m, 0.015);
}

TEST(OdometryGateTest, WithGateKeepsYawTheYawIsTakenAndThePositionHeld) {
  GateRun g(3.0, true, true);
  ASSERT_LT(g.Error(), 0.002);
  const double x0 = g.ErrorX(), y0 = g.ErrorY();
  g.sim.InjectOdometryError(0.03, 0.0, Deg2Rad(3.0));
  const FrameRecord& f = g.sim.Measure();
  // Taken, with the position held exactly at the prediction and the yaw the scan's.
  EXPECT_TRUE(f.localization.accepted) << f.localization.message;
  EXPECT_TRUE(f.localization.gated);
  EXPECT_NE(f.localization.message.find("position refused"), std::string::npos)
      << f.localization.message;
  EXPECT_NEAR(g.ErrorX(), x0 + 0.03, 1e-9);
  EXPECT_NEAR(g.ErrorY(), y0, 1e-9);
  std::printf("gate keeps yaw: yaw error after %.3f deg\n", g.ErrorYawDeg());
  EXPECT_LT(std::abs(g.ErrorYawDeg()), 0.3);
}

// The corridor plan's case on a hand-made world: a corridor 8 m long and 1.6 m wide (y 0.2 to
// 1.8 m), a 1 m door in its north wall (x 3.5 to 4.5 m) into a 3 x 2.2 m room. The robot turns a
// full circle in the corridor in front of the door (mapping both), then faces east down the
// corridor, where the view is two walls and the far end (its axis poorly fixed).
World CorridorWithDoor() {
  World w;
  w.cols = 340;  // 8.5 m
  w.rows = 180;  // 4.5 m
  w.scale = 0.025;
  w.wall.assign(size_t(w.cols) * w.rows, 1);
  auto clear = [&](double x0, double y0, double x1, double y1) {
    for (int iy = int(y0 / w.scale); iy < int(y1 / w.scale); ++iy)
      for (int ix = int(x0 / w.scale); ix < int(x1 / w.scale); ++ix)
        w.wall[size_t(iy) * w.cols + ix] = 0;
  };
  clear(0.2, 0.2, 8.2, 1.8);  // the corridor
  clear(2.5, 1.9, 5.5, 4.1);  // the room (its south wall 0.1 m thick)
  clear(3.5, 1.8, 4.5, 1.9);  // the door
  w.source = "corridor with door";
  w.Finalize();
  return w;
}

struct CorridorGateRun {
  Simulation sim;
  explicit CorridorGateRun(bool keeps_yaw) : sim(Setup(keeps_yaw), CorridorWithDoor()) {
    sim.Measure();
    for (int i = 0; i < 36; ++i) sim.Step({Motion::Kind::kTurn, Deg2Rad(10.0), {}});
  }
  static Scenario Setup(bool keeps_yaw) {
    Scenario s = GateRun::Gated(3.0, keeps_yaw, true);
    s.world = "corridor with door";
    s.start = {4.0, 1.0, 0.0};
    return s;
  }
  double ErrorX() const { return sim.robot().Estimate().x - sim.true_pose().x; }
  double ErrorY() const { return sim.robot().Estimate().y - sim.true_pose().y; }
  double ErrorYawDeg() const {
    return Rad2Deg(WrapAngle(sim.robot().Estimate().yaw - sim.true_pose().yaw));
  }
};

// 2.5 deg of yaw and 4 cm along the corridor: the scan's correction moves the position beyond
// the gate. Without gate_keeps_yaw the yaw error stays, and stays after more frames (the
// refused frame entered the map at that yaw); with it, the yaw is the scan's at once and the
// position is held where odometry put it.
TEST(OdometryGateTest, InACorridorTheOldGateKeptTheWrongYaw) {
  CorridorGateRun g(false);
  ASSERT_LT(std::hypot(g.ErrorX(), g.ErrorY()), 0.003);
  ASSERT_LT(std::abs(g.ErrorYawDeg()), 0.1);
  const double yaw0 = g.ErrorYawDeg();
  g.sim.InjectOdometryError(0.04, 0.0, Deg2Rad(2.5));
  const FrameRecord& f = g.sim.Measure();
  EXPECT_FALSE(f.localization.accepted) << f.localization.message;
  EXPECT_TRUE(f.localization.gated);
  EXPECT_NEAR(g.ErrorYawDeg(), yaw0 + 2.5, 1e-9);
  for (int i = 0; i < 5; ++i) g.sim.Measure();
  std::printf("corridor, old gate: yaw error after 5 more frames %.3f deg\n", g.ErrorYawDeg());
  EXPECT_GT(g.ErrorYawDeg(), 2.3);  // measured 2.494 deg: the scans agree with the map now
}

TEST(OdometryGateTest, InACorridorTheYawIsTakenWithThePositionHeld) {
  CorridorGateRun g(true);
  const double x0 = g.ErrorX(), y0 = g.ErrorY();
  g.sim.InjectOdometryError(0.04, 0.0, Deg2Rad(2.5));
  const FrameRecord& f = g.sim.Measure();
  EXPECT_TRUE(f.localization.accepted) << f.localization.message;
  EXPECT_TRUE(f.localization.gated) << f.localization.message;
  EXPECT_NEAR(g.ErrorX(), x0 + 0.04, 1e-9);
  EXPECT_NEAR(g.ErrorY(), y0, 1e-9);
  std::printf("corridor, gate keeps yaw: %s; yaw error %.3f deg\n", f.localization.message.c_str(),
              g.ErrorYawDeg());
  EXPECT_LT(std::abs(g.ErrorYawDeg()), 0.3);
}

// An agreement no turn can reach (more than the whole scan): the refused position takes the
// yaw with it again, exactly odometry.
TEST(OdometryGateTest, AYawThatDoesNotExplainMoreOfTheScanIsNotTaken) {
  Scenario s = CorridorGateRun::Setup(true);
  s.localization.gate_yaw_agreement = 1.0;
  Simulation sim(s, CorridorWithDoor());
  sim.Measure();
  for (int i = 0; i < 36; ++i) sim.Step({Motion::Kind::kTurn, Deg2Rad(10.0), {}});
  const double yaw0 = Rad2Deg(WrapAngle(sim.robot().Estimate().yaw - sim.true_pose().yaw));
  sim.InjectOdometryError(0.04, 0.0, Deg2Rad(2.5));
  const FrameRecord& f = sim.Measure();
  EXPECT_FALSE(f.localization.accepted) << f.localization.message;
  EXPECT_NEAR(Rad2Deg(WrapAngle(sim.robot().Estimate().yaw - sim.true_pose().yaw)), yaw0 + 2.5,
              1e-9);
}

}  // namespace
}  // namespace ceilsim
