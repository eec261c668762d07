// Negative information on a hand-made map: a 5 m x 5 m box (inner faces x = 0, x = 5, y = 0,
// y = 5) with a 0.4 m square pillar centred at (3.5, 1.5). Wall points every 2 cm, seen 5
// times each; the east wall is held 15 cm thick (a noisy map's far wall); sensor noise seen
// once: a streak of mixed pixels across the room and a few points where the robot stands.
// Scans are cast exactly from a pose against the true geometry.
#include "ceilsim/relocalization/scan_agreement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"

namespace ceilsim::relocalization {
namespace {

constexpr double kPillarX = 3.5, kPillarY = 1.5, kPillarHalf = 0.2;

struct Map {
  std::vector<Eigen::Vector2d> points;
  std::vector<uint32_t> observations;
  void Add(double x, double y, uint32_t seen) {
    points.emplace_back(x, y);
    observations.push_back(seen);
  }
};

Map BoxWithPillar() {
  Map m;
  for (double s = 0.0; s <= 5.0 + 1e-9; s += 0.02) {
    m.Add(s, 0.0, 5);
    m.Add(s, 5.0, 5);
    m.Add(0.0, s, 5);
    for (double x = 4.85; x <= 5.0 + 1e-9; x += 0.03) m.Add(x, s, 5);  // thick east wall
  }
  for (double s = -kPillarHalf; s <= kPillarHalf + 1e-9; s += 0.02) {
    m.Add(kPillarX + s, kPillarY - kPillarHalf, 5);
    m.Add(kPillarX + s, kPillarY + kPillarHalf, 5);
    m.Add(kPillarX - kPillarHalf, kPillarY + s, 5);
    m.Add(kPillarX + kPillarHalf, kPillarY + s, 5);
  }
  for (double t = 0.0; t <= 1.0; t += 0.01) m.Add(0.5 + 3.0 * t, 4.5 - 1.5 * t, 1);  // a streak
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.49, 3.01), Eigen::Vector2d(1.52, 2.98)})
    m.Add(p.x(), p.y(), 1);
  return m;
}

// Exact range from (x, y) along `bearing` to the box or the pillar (slab method).
double CastRay(double x, double y, double bearing) {
  const double ux = std::cos(bearing), uy = std::sin(bearing);
  const double inf = std::numeric_limits<double>::infinity();
  double t = inf;
  if (ux > 0) t = std::min(t, (5.0 - x) / ux);
  if (ux < 0) t = std::min(t, (0.0 - x) / ux);
  if (uy > 0) t = std::min(t, (5.0 - y) / uy);
  if (uy < 0) t = std::min(t, (0.0 - y) / uy);
  double lo = 0.0, hi = inf;
  const double o[2] = {x, y}, u[2] = {ux, uy}, c[2] = {kPillarX, kPillarY};
  for (int a = 0; a < 2; ++a) {
    if (std::abs(u[a]) < 1e-12) {
      if (std::abs(o[a] - c[a]) > kPillarHalf) return t;
      continue;
    }
    double t0 = (c[a] - kPillarHalf - o[a]) / u[a], t1 = (c[a] + kPillarHalf - o[a]) / u[a];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  return lo <= hi ? std::min(t, lo) : t;
}

// A 360-degree scan of 180 beams (every 2 deg) from `pose`, in the base frame.
std::vector<Eigen::Vector2d> Scan(const PlanarPose& pose) {
  std::vector<Eigen::Vector2d> beams;
  for (int k = 0; k < 180; ++k) {
    const double a = Deg2Rad(2.0 * k - 179.0);
    const double r = CastRay(pose.x, pose.y, pose.yaw + a);
    beams.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return beams;
}

class ScanAgreementTest : public ::testing::Test {
 protected:
  ScanAgreementTest()
      : map_(BoxWithPillar()),
        field_(map_.points, LikelihoodFieldOptions{}),
        solid_(field_, map_.points, map_.observations, SolidCellOptions{}) {}
  ScanAgreement Check(const PlanarPose& pose, const std::vector<Eigen::Vector2d>& beams) const {
    return CheckScan(field_, solid_, beams, pose, ScanAgreementOptions{});
  }
  Map map_;
  LikelihoodField field_;
  SolidCells solid_;
};

TEST_F(ScanAgreementTest, AtTheTruePoseNoBeamIsContradicted) {
  // Beams hit the pillar, run at grazing angles into the corners and end inside the thick east
  // wall; the robot stands on two noise points and the streak crosses the view.
  for (const PlanarPose& truth :
       {PlanarPose{1.5, 3.0, Deg2Rad(20.0)}, PlanarPose{4.3, 0.6, Deg2Rad(135.0)},
        PlanarPose{2.6, 1.2, Deg2Rad(-80.0)}}) {
    const ScanAgreement a = Check(truth, Scan(truth));
    EXPECT_EQ(a.beams, 180u);
    EXPECT_EQ(a.contradicted, 0u) << truth.x << "," << truth.y;
    EXPECT_GE(a.explained_share(), 0.98) << truth.x << "," << truth.y;
  }
}

TEST_F(ScanAgreementTest, TurnedHalfRoundMostBeamsAreContradicted) {
  // At (1.5, 3.0) facing the other way, the beams that ran 3.5 m east now cross the west wall
  // 1.5 m away, and those towards the pillar cross the north wall.
  const PlanarPose truth{1.5, 3.0, Deg2Rad(20.0)}, turned{1.5, 3.0, Deg2Rad(200.0)};
  const ScanAgreement a = Check(turned, Scan(truth));
  EXPECT_GT(a.contradicted_share(), 0.4);
}

TEST_F(ScanAgreementTest, TheBoxsImageIsExplainedButTheRealPillarContradictsIt) {
  // Turned 180 deg about the box centre the walls fit again (the likelihood field cannot tell
  // the two apart), but the image pose (3.5, 2.0) stands 0.3 m north of the real pillar's face,
  // where the true scan saw free space: the face spans 2 atan(0.2 / 0.3) = 67 deg of the 360
  // (34 beams), less the tangent beams at its edges.
  const PlanarPose truth{1.5, 3.0, Deg2Rad(20.0)}, image{5.0 - 1.5, 5.0 - 3.0, Deg2Rad(200.0)};
  const ScanAgreement a = Check(image, Scan(truth));
  EXPECT_GE(a.explained_share(), 0.9);
  EXPECT_GT(a.contradicted_share(), 0.1);
  EXPECT_LE(a.contradicted_share(), 34.0 / 180.0);
}

TEST_F(ScanAgreementTest, ARayThroughThePillarIsBlockedOnePastItsCornerIsNot) {
  const ScanAgreementOptions o;
  // West to east through the pillar's middle, ending at the east wall.
  EXPECT_TRUE(RayContradicted(field_, solid_, {2.0, 1.5}, {4.85, 1.5}, o));
  // Past the pillar's north-west corner 1 cm outside it (a tangent, as a slightly wrong pose
  // would cast it): not blocked.
  EXPECT_FALSE(RayContradicted(field_, solid_, {2.0, kPillarY + kPillarHalf + 0.01 - 1.0},
                               {4.0, kPillarY + kPillarHalf + 0.01 + 1.0}, o));
  // Along the thick east wall at a grazing 2 deg, ending on the north wall: not blocked.
  const double a = Deg2Rad(88.0);
  EXPECT_FALSE(RayContradicted(field_, solid_, {4.8, 0.2},
                               {4.8 + 4.8 * std::cos(a), 0.2 + 4.8 * std::sin(a)}, o));
  // Through the west wall into the space behind it (outside the map, free): blocked.
  EXPECT_TRUE(RayContradicted(field_, solid_, {1.0, 2.0}, {-0.6, 2.0}, o));
}

TEST_F(ScanAgreementTest, TheStreakAndTheNoiseAreNotSolid) {
  EXPECT_TRUE(solid_.Solid(4.95, 2.5));  // thick wall
  EXPECT_TRUE(solid_.Solid(kPillarX - kPillarHalf, kPillarY));
  EXPECT_FALSE(solid_.Solid(2.0, 3.75));  // on the streak (seen once)
  EXPECT_FALSE(solid_.Solid(1.5, 3.0));   // where the robot stands (noise seen once)
}

TEST(SolidCellsTest, ThresholdIsAShareOfTheTypicalWallCell) {
  // 0.1 m cells. Cells A, B, C hold 10 points seen 3 times (min_observations), D 3 such
  // points, E 5 points seen once.
  LikelihoodFieldOptions fo;
  fo.resolution = 0.1;
  fo.padding = 0.0;
  std::vector<Eigen::Vector2d> pts;
  std::vector<uint32_t> seen;
  auto fill = [&](double x, int n, uint32_t s) {
    for (int k = 0; k < n; ++k) pts.emplace_back(x + 0.005 * k, 0.05), seen.push_back(s);
  };
  fill(0.01, 10, 3), fill(0.11, 10, 3), fill(0.21, 10, 3), fill(0.31, 3, 3), fill(0.41, 5, 1);
  const LikelihoodField f(pts, fo);
  // Counted (>= 3 observations): 10, 10, 10, 3; 33 points, the 17th lies in a cell of 10:
  // threshold ceil(0.4 x 10) = 4.
  const SolidCells s(f, pts, seen, SolidCellOptions{});
  EXPECT_EQ(s.threshold(), 4);
  EXPECT_EQ(s.solid_cells(), 3u);
  EXPECT_TRUE(s.Solid(0.25, 0.05));
  EXPECT_FALSE(s.Solid(0.35, 0.05));
  EXPECT_FALSE(s.Solid(0.45, 0.05));
  // Without counts E counts too: 3, 5, 10, 10, 10 (38 points, the 19th in a cell of 10): still
  // 4, and E (5 points) is solid.
  const SolidCells all(f, pts, {}, SolidCellOptions{});
  EXPECT_EQ(all.threshold(), 4);
  EXPECT_TRUE(all.Solid(0.45, 0.05));
  // No point seen min_observations times: every point counts.
  const SolidCells once(f, pts, std::vector<uint32_t>(pts.size(), 1), SolidCellOptions{});
  EXPECT_EQ(once.solid_cells(), 4u);
}

TEST(SolidCellsTest, BadOptionsAndMismatchedCountsAreRefused) {
  const LikelihoodField f({{0, 0}, {1, 0}}, LikelihoodFieldOptions{});
  SolidCellOptions o;
  o.min_observations = 0;
  EXPECT_THROW(SolidCells(f, {{0, 0}}, {}, o), InputError);
  o = {};
  o.share = 1.5;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_THROW(SolidCells(f, {{0, 0}, {1, 0}}, {3}, SolidCellOptions{}), InputError);
  ScanAgreementOptions a;
  a.free_distance = 0;
  try {
    a.Validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("relocalization.agreement.free_distance"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace ceilsim::relocalization
