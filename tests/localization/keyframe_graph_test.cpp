// The pose graph back end (engine/localization/keyframe_graph.h) on the synthetic corner
// scene: a sensor driven out and back along a line, its front-end poses drifting by a known
// amount; the loop closure on the way back pulls every keyframe onto the truth.
#include "ceilsim/localization/keyframe_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"
#include "synthetic_scene.h"

namespace ceilsim::localization {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d SensorAt(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 1.0);
  return T;
}

// Out along +y from (1.5, 0.6) to (1.5, 2.0) in 0.1 m steps facing +y, a half turn in place in
// 18 deg steps, and back to (1.5, 0.6): 15 + 10 + 14 frames after the first, 2.8 m of path.
std::vector<Eigen::Isometry3d> OutAndBack() {
  std::vector<Eigen::Isometry3d> path;
  for (int i = 0; i <= 14; ++i) path.push_back(SensorAt(1.5, 0.6 + 0.1 * i, 90 * kDeg));
  for (int i = 1; i <= 10; ++i) path.push_back(SensorAt(1.5, 2.0, (90 + 18 * i) * kDeg));
  for (int i = 1; i <= 14; ++i) path.push_back(SensorAt(1.5, 2.0 - 0.1 * i, 270 * kDeg));
  return path;
}

struct GraphRun {
  KeyframeGraph graph;
  std::vector<KeyframeStep> steps;
  std::vector<Eigen::Isometry3d> truth;
};

// Feeds the path: each frame's scan is the whole scene seen from the true pose; the front end
// (and odometry) believe every drive step went 4 mm further ahead than it did (4 %, within the
// robot's belief of 5 % per metre) and every step turned 0.1 deg more anticlockwise. The robot's
// belief follows what the graph returns.
// The front end's belief of the step from `from` to `to`: 4 mm too far when it drove, and
// 0.1 deg too far anticlockwise.
Eigen::Isometry3d DriftedStep(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  const Eigen::Isometry3d step = from.inverse() * to;
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() = Eigen::AngleAxisd(0.1 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  error.translation() = Eigen::Vector3d(step.translation().norm() > 0 ? 0.004 : 0.0, 0, 0);
  return step * error;
}

GraphRun Drive(const KeyframeGraphOptions& options) {
  GraphRun run{KeyframeGraph(options), {}, OutAndBack()};
  const test::SyntheticScene scene = test::MakeCornerScene(0.03);
  Eigen::Isometry3d belief = run.truth[0];
  for (size_t i = 0; i < run.truth.size(); ++i) {
    if (i > 0) belief = belief * DriftedStep(run.truth[i - 1], run.truth[i]);
    const KeyframeStep s =
        run.graph.AddFrame(test::InFrame(scene.points, run.truth[i]), {}, belief, belief);
    belief = s.pose;
    run.steps.push_back(s);
  }
  return run;
}

double PlanarError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).head<2>().norm();
}

KeyframeGraphOptions TestOptions() {
  KeyframeGraphOptions o;
  o.keyframe_distance = 0.25;   // every third 0.1 m step...
  o.keyframe_turn = 15 * kDeg;  // ...and every 18 deg turn step
  o.front_end_edges = false;    // chain edges by local registration (the front end's: below)
  o.local_keyframes = 1;
  o.loop_min_travel = 1.5;
  o.loop_radius = 1.0;
  return o;
}

TEST(KeyframeGraph, KeyframesWhereTheRobotMovedEnough) {
  KeyframeGraphOptions o = TestOptions();
  o.loop_min_travel = 100.0;  // no loop closure: poses pass through unchanged
  GraphRun run = Drive(o);
  // Frames 0, 3, ..., 12 out (5), 15 (turn starts 0.1 m after 12: 0.3 m from it... see below),
  // each of the 10 turn steps, and every third step back.
  int keyframes = 0;
  for (const KeyframeStep& s : run.steps) keyframes += s.keyframe;
  EXPECT_EQ(size_t(keyframes), run.graph.keyframes());
  EXPECT_EQ(run.steps[0].keyframe, true);
  EXPECT_EQ(run.steps[1].keyframe, false);
  EXPECT_EQ(run.steps[2].keyframe, false);
  EXPECT_EQ(run.steps[3].keyframe, true);
  for (int i = 15; i <= 24; ++i) EXPECT_TRUE(run.steps[size_t(i)].keyframe) << i;
  EXPECT_EQ(run.graph.loop_closures(), 0);
  for (size_t i = 0; i < run.steps.size(); ++i) {
    EXPECT_FALSE(run.steps[i].optimized);
    EXPECT_TRUE(run.steps[i].local_edge || !run.steps[i].keyframe || i == 0) << i;
  }
  // Without a loop closure every frame keeps the front end's drift: after 38 steps of 0.1 deg
  // the last is 3.8 deg off and, with 28 steps of 4 mm and the lever of the yaw error, more
  // than 5 cm.
  const Eigen::Isometry3d last = run.graph.FramePose(run.truth.size() - 1);
  const Eigen::Matrix3d R = run.truth.back().linear().transpose() * last.linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 3.8 * kDeg, 1e-9);
  std::printf("last frame without loop closure: %.4f m off\n", PlanarError(last, run.truth.back()));
  EXPECT_GT(PlanarError(last, run.truth.back()), 0.05);
}

TEST(KeyframeGraph, LoopClosurePullsEveryKeyframeOntoTheTruth) {
  GraphRun run = Drive(TestOptions());
  EXPECT_GE(run.graph.loop_closures(), 1);
  int optimized = 0;
  for (const KeyframeStep& s : run.steps) optimized += s.optimized;
  EXPECT_GE(optimized, 1);
  // The scans are exact; the edges are not quite: each local registration on this scene is
  // 0.6-1.0 mm off (the same ICP bias registration_test allows, 1 mm), and the first loop
  // closure's submap is blurred by its keyframes' drift (5 mm). Those add up along the chain:
  // after the last optimization every keyframe is within 16 mm (measured 14.4 mm) and 0.1 deg
  // of the truth, where the front end alone ends 61 mm and 3.8 deg
  // off (KeyframesWhereTheRobotMovedEnough).
  const size_t n = run.truth.size();
  size_t last_keyframe = 0;
  for (size_t i = 0; i < n; ++i)
    if (run.steps[i].keyframe) last_keyframe = i;
  double worst = 0.0;
  for (size_t i = 0; i <= last_keyframe; ++i) {
    if (!run.steps[i].keyframe) continue;
    const Eigen::Isometry3d p = run.graph.FramePose(i);
    EXPECT_LT(PlanarError(p, run.truth[i]), 0.016) << "frame " << i;
    worst = std::max(worst, PlanarError(p, run.truth[i]));
    const Eigen::Matrix3d R = run.truth[i].linear().transpose() * p.linear();
    EXPECT_LT(std::abs(std::atan2(R(1, 0), R(0, 0))), 0.1 * kDeg) << "frame " << i;
    EXPECT_NEAR(p.translation().z(), 1.0, 1e-12);  // the mount's height is kept
  }
  std::printf("worst keyframe error after the loop closures: %.4f m\n", worst);
}

TEST(KeyframeGraph, FrontEndChainReproducesTheFrontEndUntilALoopCloses) {
  KeyframeGraphOptions o = TestOptions();
  o.front_end_edges = true;
  o.loop_min_travel = 100.0;  // no loop closure
  GraphRun open = Drive(o);
  // Without a loop the chain edges are the front end's own motion: every keyframe stays
  // exactly where the front end put it (here: the drifting belief).
  Eigen::Isometry3d belief = open.truth[0];
  for (size_t i = 0; i < open.truth.size(); ++i) {
    if (i > 0) belief = belief * DriftedStep(open.truth[i - 1], open.truth[i]);
    EXPECT_LT(PlanarError(open.graph.FramePose(i), belief), 1e-9) << i;
    EXPECT_FALSE(open.steps[i].optimized);
  }
  // With loops the chain bends back onto the old keyframes. This front end drifts 1 deg per
  // metre, five times the chain's belief (chain_yaw_sigma_per_m 0.002 rad/m), so the graph
  // trusts the chain too much and spreads only part of the loop's correction: the worst
  // keyframe ends 39 mm / 1.1 deg off (measured), against the front end's 61 mm / 3.8 deg.
  o.loop_min_travel = 1.5;
  GraphRun closed = Drive(o);
  EXPECT_GE(closed.graph.loop_closures(), 1);
  size_t last_keyframe = 0;
  for (size_t i = 0; i < closed.truth.size(); ++i)
    if (closed.steps[i].keyframe) last_keyframe = i;
  double worst = 0.0, worst_yaw = 0.0;
  for (size_t i = 0; i <= last_keyframe; ++i) {
    if (!closed.steps[i].keyframe) continue;
    const Eigen::Isometry3d p = closed.graph.FramePose(i);
    worst = std::max(worst, PlanarError(p, closed.truth[i]));
    const Eigen::Matrix3d R = closed.truth[i].linear().transpose() * p.linear();
    worst_yaw = std::max(worst_yaw, std::abs(std::atan2(R(1, 0), R(0, 0))));
  }
  std::printf("front-end chain: worst keyframe %.4f m, %.3f deg after the loop closures\n", worst,
              worst_yaw / kDeg);
  EXPECT_LT(worst, 0.045);
  EXPECT_LT(worst_yaw, 1.5 * kDeg);
}

TEST(KeyframeGraph, LoopClosureRefusedWhenItMovesThePoseTooFar) {
  KeyframeGraphOptions o = TestOptions();
  o.loop_max_translation = 0.001;  // the drift is larger than this: every loop is refused
  GraphRun run = Drive(o);
  EXPECT_EQ(run.graph.loop_closures(), 0);
  bool said = false;
  for (const KeyframeStep& s : run.steps)
    said = said || s.message.find("loop closure refused: moves the pose") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(KeyframeGraph, BadInputIsNamed) {
  KeyframeGraphOptions o;
  o.keyframe_distance = -1;
  EXPECT_THROW({ KeyframeGraph g(o); }, InputError);
  o = KeyframeGraphOptions();
  o.chain_sigma_floor = 0.0;  // a turn in place would get an infinitely stiff chain edge
  EXPECT_THROW({ KeyframeGraph g(o); }, InputError);
  o = KeyframeGraphOptions();
  o.chain_yaw_sigma_per_m = -1.0;
  EXPECT_THROW({ KeyframeGraph g(o); }, InputError);
  o = KeyframeGraphOptions();
  o.local_keyframes = 0;
  try {
    KeyframeGraph g(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pose_graph.local_keyframes = 0"), std::string::npos);
  }
  KeyframeGraph g;
  EXPECT_THROW(
      g.AddFrame({Eigen::Vector3d(1, 0, 0)}, {1.0, 2.0}, SensorAt(0, 0, 0), SensorAt(0, 0, 0)),
      std::invalid_argument);
}

}  // namespace
}  // namespace ceilsim::localization
