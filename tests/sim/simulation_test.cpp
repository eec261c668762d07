#include "ceilsim/sim/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/mapping/point_map.h"

namespace ceilsim {
namespace {

// A 5 m x 5 m box: 200 x 200 cells of 0.025 m, a one-cell wall all round, so the free interior
// is x, y in [0.025, 4.975].
World Box() {
  World w;
  w.cols = w.rows = 200;
  w.scale = 0.025;
  w.wall.assign(200 * 200, 0);
  for (int i = 0; i < 200; ++i) {
    w.wall[i] = w.wall[199 * 200 + i] = 1;
    w.wall[i * 200] = w.wall[i * 200 + 199] = 1;
  }
  w.source = "box";
  w.Finalize();
  return w;
}

Scenario Quiet() {
  Scenario s = DefaultScenario();
  s.world = "box";
  s.tour = false;
  s.camera.intrinsics.width = 32;
  s.camera.intrinsics.height = 24;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kOdometry;
  // The report's map: one frame makes points (the fused map confirms a surfel in its second
  // frame), at the exact positions these tests work out.
  s.map.method = MapMethod::kReport;
  s.start = {2.5, 2.5, 0.0};
  return s;
}

TEST(SimulationTest, DriveIntoAWallStopsShortByTheRadius) {
  Simulation sim(Quiet(), Box());
  EXPECT_FALSE(sim.Drive(10.0));  // east wall's inner face is at x = 4.975
  // Stopped within one sampling step (0.00625 m) before x = 4.975 - 0.2.
  EXPECT_LE(sim.true_pose().x, 4.775 + 1e-9);
  EXPECT_GT(sim.true_pose().x, 4.775 - 0.00625 - 1e-9);
  EXPECT_EQ(sim.bumps(), 1);
  EXPECT_EQ(sim.robot().Bumps(), 1);  // the robot learns that it bumped...
  // ...and, with no odometry noise, believes exactly the true motion (never told where it is).
  EXPECT_NEAR(sim.robot().Estimate().x, sim.true_pose().x, 1e-12);
}

TEST(SimulationTest, OdometryNoiseMovesTheEstimateNotTheTruth) {
  Scenario s = Quiet();
  s.odometry = OdometryNoise::Default(3);
  Simulation sim(s, Box());
  for (int i = 0; i < 10; ++i) sim.Drive(0.1);
  EXPECT_NEAR(sim.true_pose().x, 3.5, 1e-12);
  EXPECT_NEAR(sim.true_pose().y, 2.5, 1e-12);
  EXPECT_GT(std::abs(sim.robot().Estimate().x - 3.5) + std::abs(sim.robot().Estimate().yaw), 1e-6);
  // The yaw bias is 0.5 deg per metre: after 1 m the estimate is turned by 0.5 deg + noise 0.
  EXPECT_NEAR(sim.robot().Estimate().yaw, 0.5 * kPi / 180.0, 1e-12);
}

TEST(SimulationTest, MeasureWithExactPoseMapsTheTrueSurface) {
  Simulation sim(Quiet(), Box());
  sim.Measure();
  EXPECT_GT(sim.map().NumPoints(), 100u);
  const auto score = sim.ScoreMap();
  EXPECT_LT(score.accuracy_max, 0.02);  // averaging within r = 0.02 only
  EXPECT_GT(score.completeness, 0.99);
  // The wall straight ahead: x = 4.975 from x = 2.5 at the centre rows.
  const ImageF& r = sim.last_measurement().range;
  EXPECT_NEAR(r.at(16, 12) * sim.last_measurement().intrinsics.UnitRay(16, 12).x(), 2.475, 1e-5);
}

TEST(SimulationTest, TheReportsMapIsBandedByTheNearestRangeRecordedInItsVoxel) {
  // The report's map keeps no ranges; the simulator records the nearest range inserted in each
  // voxel. One frame from the middle of the 5 m box (camera at x = 2.5): the wall ahead is
  // 2.475 m away and the farthest point seen about 3.4 m, so every point is banded, in 0-2 m
  // (the floor near the robot) or 2-4 m (the wall, the far floor and ceiling).
  Simulation sim(Quiet(), Box());
  sim.Measure();
  Simulation::MapScore score = sim.ScoreMap();
  ASSERT_EQ(score.bands.size(), 4u);
  EXPECT_EQ(score.unbanded, 0u);
  EXPECT_EQ(score.bands[0].points + score.bands[1].points, sim.map().NumPoints());
  EXPECT_GT(score.bands[1].points, 0u);
  EXPECT_EQ(score.bands[2].points + score.bands[3].points, 0u);
  const size_t near_before = score.bands[0].points;
  // 1.2 m closer the wall is 1.275 m away: its voxels now hold a range below 2 m.
  for (int i = 0; i < 12; ++i) sim.Drive(0.1);
  sim.Measure();
  score = sim.ScoreMap();
  EXPECT_EQ(score.unbanded, 0u);
  size_t total = 0;
  for (const auto& b : score.bands) total += b.points;
  EXPECT_EQ(total, sim.map().NumPoints());
  EXPECT_GT(score.bands[0].points, near_before);
  EXPECT_LT(score.bands[0].mean, 0.02);  // exact poses, no noise: the averaging's error only
}

TEST(SimulationTest, KidnapIntoAWallIsRefused) {
  Simulation sim(Quiet(), Box());
  EXPECT_THROW(sim.Kidnap({0.1, 2.5, 0.0}), InputError);
  sim.Kidnap({1.0, 1.0, 1.0});
  EXPECT_DOUBLE_EQ(sim.true_pose().x, 1.0);
  EXPECT_DOUBLE_EQ(sim.robot().Estimate().x, 2.5);  // the robot was not told
}

TEST(SimulationTest, SensorHeightMustBeBetweenFloorAndCeiling) {
  Simulation sim(Quiet(), Box());
  EXPECT_THROW(sim.SetSensorHeight(2.6), InputError);
  EXPECT_THROW(sim.SetSensorHeight(0.0), InputError);
  sim.SetSensorHeight(2.4);  // a ceiling robot looking down
  sim.SetSensorPitch(-kPi / 2);
  sim.Measure();
  // Straight down from 2.4 m: the centre pixels see the floor at 2.4 m.
  EXPECT_NEAR(sim.last_measurement().range.at(16, 12), 2.4, 0.01);
}

TEST(SimulationTest, StartInAWallIsAnInputError) {
  Scenario s = Quiet();
  s.start = {0.05, 2.5, 0.0};
  EXPECT_THROW(Simulation(s, Box()), InputError);
}

TEST(SimulationTest, TheDefaultTourIsLongVisitsEveryRoomAndNeverBumps) {
  Scenario s = DefaultScenario();
  s.camera.intrinsics.width = 16;
  s.camera.intrinsics.height = 12;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kOdometry;
  Simulation sim(s);
  double length = 0.0;
  for (const Motion& m : DefaultTour(s))
    if (m.kind == Motion::Kind::kDrive) length += std::abs(m.value);
  EXPECT_GE(length, 30.0);
  bool room[4] = {false, false, false, false};  // SW, NW, SE, NE (docs/world.md)
  while (sim.StepScript()) {
    const PlanarPose& p = sim.true_pose();
    const bool east = p.x > 5.1;
    room[(east ? 2 : 0) + (p.y > (east ? 4.525 : 4.1) ? 1 : 0)] = true;
  }
  EXPECT_NEAR(sim.distance_travelled(), length, 1e-9);
  EXPECT_EQ(sim.bumps(), 0);
  EXPECT_TRUE(room[0] && room[1] && room[2] && room[3]);
}

TEST(SimulationTest, SameSeedSameTrajectoryAndMapWithOneOrTwoThreads) {
  Scenario s = DefaultScenario();
  s.camera.intrinsics.width = 64;
  s.camera.intrinsics.height = 48;
  s.tour = false;
  s.motions = {{Motion::Kind::kDrive, 0.3, {}},
               {Motion::Kind::kTurn, 0.3, {}},
               {Motion::Kind::kDrive, 0.2, {}}};
  s.camera.threads = 1;
  Simulation a(s);
  while (a.StepScript()) {
  }
  s.camera.threads = 2;
  Simulation b(s);
  while (b.StepScript()) {
  }
  ASSERT_EQ(a.frames().size(), b.frames().size());
  EXPECT_EQ(a.last_measurement().range.data, b.last_measurement().range.data);
  EXPECT_EQ(a.robot().Estimate().x, b.robot().Estimate().x);
  EXPECT_EQ(a.robot().Estimate().yaw, b.robot().Estimate().yaw);
  const auto pa = a.map().Points(), pb = b.map().Points();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i].position, pb[i].position);
}

// The same for both map methods, with the fused map's normals and sigmas: the fused map is
// sequential in pixel order, so the render's thread count cannot reach it.
TEST(SimulationTest, BothMapMethodsAreTheSameBytesWithOneOrThreeThreads) {
  for (const MapMethod method : {MapMethod::kReport, MapMethod::kFused}) {
    Scenario s = DefaultScenario();
    s.camera.intrinsics.width = 80;
    s.camera.intrinsics.height = 60;
    s.tour = false;
    s.map.method = method;
    s.motions = {{Motion::Kind::kDrive, 0.3, {}}, {Motion::Kind::kTurn, 0.3, {}}};
    std::vector<std::vector<MapPoint>> maps;
    for (const int threads : {1, 3}) {
      s.camera.threads = threads;
      Simulation sim(s);
      while (sim.StepScript()) {
      }
      maps.push_back(sim.map().Points());
    }
    ASSERT_GT(maps[0].size(), 100u) << ToString(method);
    ASSERT_EQ(maps[0].size(), maps[1].size());
    for (size_t i = 0; i < maps[0].size(); ++i) {
      ASSERT_EQ(maps[0][i].position, maps[1][i].position);
      ASSERT_EQ(maps[0][i].normal, maps[1][i].normal);
      ASSERT_EQ(maps[0][i].sigma, maps[1][i].sigma);
      ASSERT_EQ(maps[0][i].count, maps[1][i].count);
    }
    if (method == MapMethod::kFused) {
      for (const MapPoint& p : maps[0]) ASSERT_NEAR(p.normal.norm(), 1.0, 1e-6);
    }
  }
}

double MaxMapX(const Simulation& sim) {
  double x = -1e9;
  for (const MapPoint& p : sim.map().Points()) x = std::max(x, p.position.x());
  return x;
}

TEST(SimulationTest, OdometryDeltaIsWhatTheWheelsReportedSinceTheLastFrame) {
  Simulation sim(Quiet(), Box());
  sim.Measure();
  EXPECT_EQ(sim.frames().back().odometry_delta.x, 0.0);
  sim.Drive(0.3);
  const FrameRecord& a = sim.Measure();
  EXPECT_EQ(a.odometry_delta.x, 0.3);  // one drive composes exactly
  EXPECT_EQ(a.odometry_delta.y, 0.0);
  EXPECT_EQ(a.odometry_delta.yaw, 0.0);
  EXPECT_FALSE(a.bumped);
  sim.Turn(0.5);
  EXPECT_EQ(sim.Measure().odometry_delta.yaw, 0.5);
  EXPECT_FALSE(sim.Drive(10.0));
  const FrameRecord& c = sim.Measure();
  EXPECT_TRUE(c.bumped);
  EXPECT_GT(c.odometry_delta.x, 1.0);
}

TEST(SimulationTest, AnExternalEstimateBuildsTheMapAndLeavesTheTruth) {
  // The east wall's face is at x = 4.975; the true camera at x = 2.5 sees it 2.475 m ahead.
  // Told the camera is at x = 2.6, the map puts the wall at 5.075.
  Scenario s = Quiet();
  s.localization.mode = LocalizationMode::kExternal;
  Simulation sim(s, Box());
  sim.Measure();
  EXPECT_TRUE(sim.frame_open());
  EXPECT_EQ(sim.map().NumPoints(), 0u);  // waits for the estimate
  Pose p = sim.frames().back().estimate;
  p.position.x() = 2.6;
  sim.SetEstimate(p);
  EXPECT_FALSE(sim.frame_open());
  EXPECT_GT(sim.map().NumPoints(), 100u);
  EXPECT_NEAR(MaxMapX(sim), 5.075, 1e-5);
  EXPECT_EQ(sim.frames().back().estimate.position.x(), 2.6);
  EXPECT_EQ(sim.frames().back().truth.position.x(), 2.5);
  EXPECT_EQ(sim.true_pose().x, 2.5);
  EXPECT_EQ(sim.EstimatedTrajectory()[0].pose.translation().x(), 2.6);
  EXPECT_EQ(sim.TrueTrajectory()[0].pose.translation().x(), 2.5);
  // Odometry continues from the outside estimate; a frame given no estimate enters the map at
  // that belief when the next one starts.
  sim.Drive(0.1);
  EXPECT_NEAR(sim.robot().Estimate().x, 2.7, 1e-12);
  sim.Measure();
  EXPECT_TRUE(sim.frame_open());
  sim.Measure();
  EXPECT_NEAR(sim.frames()[1].estimate.position.x(), 2.7, 1e-12);
  EXPECT_NEAR(MaxMapX(sim), 5.075, 1e-5);  // 2.7 + 2.375
  sim.FinishFrame();
  EXPECT_FALSE(sim.frame_open());
}

TEST(SimulationTest, AnExternalEstimateIsRefusedWhenTheRobotLocalizesItself) {
  Simulation sim(Quiet(), Box());  // mode odometry
  sim.Measure();
  try {
    sim.SetEstimate(Pose{});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs mode 'external'"), std::string::npos) << e.what();
  }
  Scenario s = Quiet();
  s.localization.mode = LocalizationMode::kExternal;
  Simulation ext(s, Box());
  Pose bad;
  bad.yaw = NAN;
  EXPECT_THROW(ext.SetEstimate(bad), InputError);
}

}  // namespace
}  // namespace ceilsim
