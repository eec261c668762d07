// The relocalizer's free space on a hand-built map: a 4 m x 3 m box of wall points in the
// height band, floor points only in its west part, and one wall-foot point behind the east
// wall (what depth noise puts there). Grid: field cells of 0.04 m, so that no 0.1 m free cell's
// centre lies on a field cell's edge and every distance below is exact.
#include <gtest/gtest.h>

#include <vector>

#include "ceilsim/core/io.h"
#include "ceilsim/relocalization/relocalizer.h"
#include "ceilsim/relocalization/scan_agreement.h"

namespace ceilsim::relocalization {
namespace {

// Walls through the centres of the field cells [0, 0.04) and [4.0, 4.04) in x, [0, 0.04) and
// [3.0, 3.04) in y, at the sensor's height (0.5 m).
std::vector<Eigen::Vector3d> Box() {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.02 + 0.01 * i;
    pts.emplace_back(t, 0.02, 0.5);
    if (t <= 3.02) pts.emplace_back(0.02, t, 0.5), pts.emplace_back(4.02, t, 0.5);
    pts.emplace_back(t, 3.02, 0.5);
  }
  // Floor points at x in [0.325, 1.575], y in [0.125, 2.875]: the 0.1 m cells 3..15 x 1..28.
  for (int i = 0; i <= 25; ++i)
    for (int j = 0; j <= 55; ++j) pts.emplace_back(0.325 + 0.05 * i, 0.125 + 0.05 * j, 0.0);
  pts.emplace_back(4.225, 1.525, 0.05);  // behind the east wall
  return pts;
}

RelocalizerOptions Options(double reach) {
  RelocalizerOptions o;
  o.field.resolution = 0.04;
  o.robot_radius = 0.2;  // free cells keep 0.1 m from the solid cells
  o.free_reach = reach;
  o.initial_particles = 1000;
  o.particles = 500;
  return o;
}

// Clear cells (centre >= 0.1 m from a wall cell's centre): x cells 1..38 (the centre 0.15 m
// lies in the field cell [0.12, 0.16), 0.12 m from the wall's; 0.05 m in [0.04, 0.08), 0.04 m),
// y cells 1..28. The floor cells 3..15 x 1..28, dilated by one: 15 x 28 = 420 cells; behind
// the east wall the wall-foot point's cell dilated by one: 3 x 3 = 9 more (kept as before).
TEST(FreeSpaceTest, FloorEvidenceDilatedByOneWithoutReach) {
  const Relocalizer r(Box(), 0.5, 0.0, Options(0.0));
  EXPECT_EQ(r.free_cells(), 429u);
  EXPECT_NEAR(r.free_area(), 4.29, 1e-9);
  EXPECT_TRUE(r.InFreeSpace(1.65, 1.5));   // cell 16: dilation
  EXPECT_FALSE(r.InFreeSpace(1.75, 1.5));  // cell 17
  EXPECT_FALSE(r.InFreeSpace(0.15, 1.5));  // cell 1: clear, no floor seen near it
}

// Reach 1.0 m = 10 cells along clear cells: x cells 1..26, every clear row: 26 x 28 = 728,
// and the 9 cells behind the east wall, which do not grow (outside, a ray east meets no wall).
TEST(FreeSpaceTest, ReachesAMetreFromTheFloorEvidenceInsideTheWalls) {
  const Relocalizer r(Box(), 0.5, 0.0, Options(1.0));
  EXPECT_EQ(r.free_cells(), 737u);
  EXPECT_NEAR(r.free_area(), 7.37, 1e-9);
  EXPECT_TRUE(r.InFreeSpace(0.15, 1.5));    // cell 1
  EXPECT_TRUE(r.InFreeSpace(2.65, 0.15));   // cell 26, row 1
  EXPECT_FALSE(r.InFreeSpace(2.75, 1.5));   // cell 27: 11 cells from the evidence
  EXPECT_FALSE(r.InFreeSpace(3.85, 1.5));   // clear, too far
  EXPECT_TRUE(r.InFreeSpace(4.25, 1.55));   // the wall-foot cell
  EXPECT_FALSE(r.InFreeSpace(4.45, 1.55));  // its neighbour: not enclosed
  EXPECT_NEAR(Relocalizer(Box(), 0.5, 0.0, Options(0.5)).free_area(), 5.97, 1e-9);  // 21 x 28 + 9
}

// A beam is explained by a map point seen repeatedly: one noise point seen once in the middle
// of the box (2.0, 1.5) is an obstacle of the filter's likelihood field but not of the
// agreement's, where the nearest obstacle is the wall 1.48 m away (y = 0.02 and 3.02).
TEST(FreeSpaceTest, TheAgreementIgnoresPointsSeenOnce) {
  PointCloud map;
  map.points = Box();
  map.counts.assign(map.points.size(), 5);
  map.points.emplace_back(2.0, 1.5, 0.5);
  map.counts.push_back(1);
  const Relocalizer r(map, 0.5, 0.0, Options(1.0));
  EXPECT_LT(r.field().Distance(2.0, 1.5), 1e-9);
  EXPECT_NEAR(r.explain_field().Distance(2.0, 1.5), 1.48, 0.041);  // one 0.04 m cell
  RelocalizerOptions all = Options(1.0);
  all.explain_by_repeated = false;
  EXPECT_LT(Relocalizer(map, 0.5, 0.0, all).explain_field().Distance(2.0, 1.5), 1e-9);
  // The beam 0.5 m ahead of (1.5, 1.5, 0) ends on the noise point: explained only by it.
  const std::vector<Eigen::Vector2d> beam = {{0.5, 0.0}};
  const PlanarPose at{1.5, 1.5, 0.0};
  EXPECT_EQ(CountExplained(r.explain_field(), beam, at, {}), 0u);
  EXPECT_EQ(CountExplained(r.field(), beam, at, {}), 1u);
}

}  // namespace
}  // namespace ceilsim::relocalization
