#include "ceilsim/localization/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ceilsim::localization {
namespace {

constexpr double kDeg = M_PI / 180.0;

PoseGraphEdge Edge(int from, int to, Pose2 z, double info = 1.0, bool robust = false) {
  PoseGraphEdge e;
  e.from = from;
  e.to = to;
  e.measurement = z;
  e.information = info * Eigen::Matrix3d::Identity();
  e.robust = robust;
  return e;
}

TEST(PoseGraph, BetweenAndComposeByHand) {
  // a at (1, 2) facing +y; b one metre ahead of it, facing -x: (1, 0, +90 deg) in a's frame.
  const Pose2 a{1, 2, 90 * kDeg}, b{1, 3, 180 * kDeg};
  const Pose2 r = Between(a, b);
  EXPECT_NEAR(r.x, 1.0, 1e-12);
  EXPECT_NEAR(r.y, 0.0, 1e-12);
  EXPECT_NEAR(r.yaw, 90 * kDeg, 1e-12);
  const Pose2 c = Compose(a, r);
  EXPECT_NEAR(c.x, b.x, 1e-12);
  EXPECT_NEAR(c.y, b.y, 1e-12);
  EXPECT_NEAR(std::abs(c.yaw), M_PI, 1e-12);  // wrapped to (-pi, pi]
}

TEST(PoseGraph, ChainWithLoopSharesTheErrorEqually) {
  // Odometry says 1 m and 1 m, the loop closure 2.3 m, all with the same information:
  // minimising (x1 - 1)^2 + (x2 - x1 - 1)^2 + (x2 - 2.3)^2 gives x1 = 1.1, x2 = 2.2, and each
  // edge is 0.1 m off.
  PoseGraph g;
  g.AddNode({0, 0, 0});
  g.AddNode({1, 0, 0});
  g.AddNode({2, 0, 0});
  g.AddEdge(Edge(0, 1, {1, 0, 0}));
  g.AddEdge(Edge(1, 2, {1, 0, 0}));
  g.AddEdge(Edge(0, 2, {2.3, 0, 0}));
  const PoseGraphResult r = g.Optimize();
  ASSERT_TRUE(r.solved);
  EXPECT_NEAR(r.initial_chi2, 0.09, 1e-12);
  EXPECT_NEAR(g.nodes()[0].x, 0.0, 0.0);  // held
  EXPECT_NEAR(g.nodes()[1].x, 1.1, 1e-9);
  EXPECT_NEAR(g.nodes()[2].x, 2.2, 1e-9);
  EXPECT_NEAR(g.nodes()[1].y, 0.0, 1e-12);
  EXPECT_NEAR(r.final_chi2, 3 * 0.01, 1e-9);
}

TEST(PoseGraph, InformationDecidesWhoseErrorItIs) {
  // The same, with the second odometry edge 100x less certain: it takes nearly all the
  // error: x1 = 1 + 0.3 / 102, x2 = 2.3 - 0.3 / 102 (from the normal equations:
  // with weights 1, 0.01, 1 the residuals are 0.3 * (1, 100, 1) / 102).
  PoseGraph g;
  g.AddNode({0, 0, 0});
  g.AddNode({1, 0, 0});
  g.AddNode({2, 0, 0});
  g.AddEdge(Edge(0, 1, {1, 0, 0}));
  g.AddEdge(Edge(1, 2, {1, 0, 0}, 0.01));
  g.AddEdge(Edge(0, 2, {2.3, 0, 0}));
  ASSERT_TRUE(g.Optimize().solved);
  EXPECT_NEAR(g.nodes()[1].x, 1.0 + 0.3 / 102, 1e-9);
  EXPECT_NEAR(g.nodes()[2].x, 2.3 - 0.3 / 102, 1e-9);
}

TEST(PoseGraph, SquareLoopFromPerturbedStartIsExact) {
  // A 2 m square driven counter-clockwise: each edge 2 m ahead then 90 deg left; the loop
  // closes at node 4 = node 0's place. Nodes start off by up to 0.3 m and 10 deg.
  PoseGraph g;
  const Pose2 truth[5] = {
      {0, 0, 0}, {2, 0, 90 * kDeg}, {2, 2, 180 * kDeg}, {0, 2, -90 * kDeg}, {0, 0, 0}};
  g.AddNode(truth[0]);
  for (int i = 1; i < 5; ++i)
    g.AddNode({truth[i].x + 0.3 * (i % 2), truth[i].y - 0.2, truth[i].yaw + 10 * kDeg});
  for (int i = 0; i < 4; ++i) g.AddEdge(Edge(i, i + 1, Between(truth[i], truth[i + 1]), 10.0));
  g.AddEdge(Edge(4, 0, {0, 0, 0}, 100.0));  // node 4 is node 0
  const PoseGraphResult r = g.Optimize();
  ASSERT_TRUE(r.solved);
  EXPECT_LT(r.iterations, 10);
  EXPECT_NEAR(r.final_chi2, 0.0, 1e-12);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(g.nodes()[size_t(i)].x, truth[i].x, 1e-9) << i;
    EXPECT_NEAR(g.nodes()[size_t(i)].y, truth[i].y, 1e-9) << i;
    EXPECT_NEAR(std::remainder(g.nodes()[size_t(i)].yaw - truth[i].yaw, 2 * M_PI), 0.0, 1e-9) << i;
  }
}

TEST(PoseGraph, YawErrorOfTheLoopIsSharedByTheTurns) {
  // Four quarter turns in place, each measured 1 deg too far (91 deg): back at the start the
  // loop closure's yaw misses by 4 deg. Equal yaw information on the 5 edges gives each
  // 0.8 deg of it (positions stay at 0: nothing couples them to the yaw here).
  PoseGraph g;
  for (int i = 0; i < 5; ++i) g.AddNode({0, 0, std::remainder(i * 91 * kDeg, 2 * M_PI)});
  for (int i = 0; i < 4; ++i) g.AddEdge(Edge(i, i + 1, {0, 0, 91 * kDeg}, 1.0));
  g.AddEdge(Edge(4, 0, {0, 0, 0}, 1.0));
  EXPECT_NEAR(g.Optimize().initial_chi2, std::pow(4 * kDeg, 2), 1e-12);
  for (const PoseGraphEdge& e : g.edges())
    EXPECT_NEAR(std::abs(g.EdgeError(e)(2)), 0.8 * kDeg, 1e-9);
  for (const Pose2& p : g.nodes()) EXPECT_NEAR(std::hypot(p.x, p.y), 0.0, 1e-12);
}

TEST(PoseGraph, RobustKernelIgnoresAWrongLoopClosure) {
  // A chain that odometry knows to 1 cm (information 1e4) and a wrong loop closure 1 m off.
  // Plain least squares (same information) splits it in three: x2 = 3 - 1/3 m. The Cauchy
  // kernel (c = 3) weighs the wrong edge by w = 1 / (1 + 1e4 (1 - d)^2 / 9) ~ 9.03e-4, so
  // x2 = 2 + d with d = 2w / (1 + 2w) ~ 1.80 mm (the chain weighs 1e4 / 2 against w 1e4).
  for (const bool robust : {false, true}) {
    PoseGraph g;
    g.AddNode({0, 0, 0});
    g.AddNode({1, 0, 0});
    g.AddNode({2, 0, 0});
    g.AddEdge(Edge(0, 1, {1, 0, 0}, 1e4));
    g.AddEdge(Edge(1, 2, {1, 0, 0}, 1e4));
    g.AddEdge(Edge(0, 2, {3, 0, 0}, 1e4, robust));
    ASSERT_TRUE(g.Optimize().solved);
    if (robust)
      EXPECT_NEAR(g.nodes()[2].x, 2.0018, 5e-5);
    else
      EXPECT_NEAR(g.nodes()[2].x, 3.0 - 1.0 / 3.0, 1e-9);
  }
}

TEST(PoseGraph, UnconstrainedNodeIsReportedNotInvented) {
  PoseGraph g;
  g.AddNode({0, 0, 0});
  g.AddNode({1, 0, 0});
  g.AddNode({5, 5, 0});  // no edge reaches it
  g.AddEdge(Edge(0, 1, {1, 0, 0}));
  const PoseGraphResult r = g.Optimize();
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(g.nodes()[2].x, 5.0);
}

TEST(PoseGraph, BadEdgesThrow) {
  PoseGraph g;
  g.AddNode({0, 0, 0});
  g.AddNode({1, 0, 0});
  EXPECT_THROW(g.AddEdge(Edge(0, 2, {1, 0, 0})), std::invalid_argument);
  EXPECT_THROW(g.AddEdge(Edge(1, 1, {1, 0, 0})), std::invalid_argument);
  PoseGraphEdge e = Edge(0, 1, {1, 0, 0});
  e.information(0, 1) = 0.5;  // not symmetric
  EXPECT_THROW(g.AddEdge(e), std::invalid_argument);
  e = Edge(0, 1, {1, 0, 0}, -1.0);  // negative definite
  EXPECT_THROW(g.AddEdge(e), std::invalid_argument);
  e = Edge(0, 1, {1, 0, 0});
  e.information(2, 2) = NAN;
  EXPECT_THROW(g.AddEdge(e), std::invalid_argument);
  EXPECT_TRUE(g.edges().empty());
}

}  // namespace
}  // namespace ceilsim::localization
