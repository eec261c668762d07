// Exact casting and the marcher against ranges worked out by hand in a 5 m box
// (test_worlds.h: free interior x, y in [0.025, 4.975), floor 0, ceiling 2.5).
#include "ceilsim/sensor/exact_caster.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/random.h"
#include "ceilsim/sensor/march_caster.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"
#include "test_worlds.h"

namespace ceilsim {
namespace {

using Eigen::Vector3d;
const double kSqrt2 = std::sqrt(2.0);

double Exact(const World& w, const Vector3d& o, const Vector3d& d, double max_range = 20.0) {
  return CastRay(w, o, d.normalized(), max_range, CastMethod::kExact, 0.01);
}
double March(const World& w, const Vector3d& o, const Vector3d& d, double step = 0.01) {
  return CastRay(w, o, d.normalized(), 20.0, CastMethod::kMarch, step);
}

// An independent reference: a plain cell-by-cell walk that checks wall, floor and ceiling in
// every cell (no clearance skipping, no planes), and every filled voxel by its own slab test.
double Reference(const World& w, const Vector3d& o, const Vector3d& d, double t_max) {
  double best = kNoHit;
  for (const VoxelObject& ob : w.objects)
    for (int k = 0; k < ob.nz; ++k)
      for (int j = 0; j < ob.ny; ++j)
        for (int i = 0; i < ob.nx; ++i) {
          if (!ob.Filled(i, j, k)) continue;
          const Vector3d lo = ob.position + ob.voxel * Vector3d(i, j, k);
          const Vector3d hi = lo + Vector3d::Constant(ob.voxel);
          double tn = 0.0, tf = kNoHit;
          for (int a = 0; a < 3; ++a) {
            double t1 = (lo[a] - o[a]) / d[a], t2 = (hi[a] - o[a]) / d[a];
            if (t1 > t2) std::swap(t1, t2);
            tn = std::max(tn, t1), tf = std::min(tf, t2);
          }
          if (tn <= tf) best = std::min(best, tn);
        }
  Eigen::Vector2i c = w.CellOf(o.x(), o.y());
  double t_in = 0.0;
  for (;;) {
    if (t_in > t_max || t_in >= best) break;
    if (w.IsWall(c.x(), c.y())) return std::min(best, t_in);
    const Eigen::Vector2d lo = w.CellMin(c.x(), c.y());
    const double tx = d.x() > 0 ? (lo.x() + w.scale - o.x()) / d.x() : d.x() < 0 ? (lo.x() - o.x()) / d.x() : kNoHit;
    const double ty = d.y() > 0 ? (lo.y() + w.scale - o.y()) / d.y() : d.y() < 0 ? (lo.y() - o.y()) / d.y() : kNoHit;
    const double t_out = std::min(tx, ty);
    const double f = w.FloorAt(c.x(), c.y());
    if (o.z() + t_in * d.z() <= f) return std::min(best, t_in);
    if (d.z() < 0 && (f - o.z()) / d.z() <= t_out) return std::min(best, (f - o.z()) / d.z());
    if (d.z() > 0 && (w.ceiling - o.z()) / d.z() <= t_out) return std::min(best, (w.ceiling - o.z()) / d.z());
    t_in = t_out;
    if (tx <= ty) c.x() += d.x() > 0 ? 1 : -1;
    if (ty <= tx) c.y() += d.y() > 0 ? 1 : -1;
  }
  return best <= t_max ? best : kNoHit;
}

TEST(ExactCaster, BoxWallsFloorAndCeiling) {
  const World w = test::Box();
  const Vector3d o(2.5, 2.5, 1.0);
  EXPECT_NEAR(Exact(w, o, {1, 0, 0}), 2.475, 1e-9);   // east wall face x = 4.975
  EXPECT_NEAR(Exact(w, o, {-1, 0, 0}), 2.475, 1e-9);  // west wall face x = 0.025
  EXPECT_NEAR(Exact(w, o, {0, 1, 0}), 2.475, 1e-9);
  EXPECT_NEAR(Exact(w, o, {0, -1, 0}), 2.475, 1e-9);
  EXPECT_NEAR(Exact(w, o, {0, 0, -1}), 1.0, 1e-12);   // floor
  EXPECT_NEAR(Exact(w, o, {0, 0, 1}), 1.5, 1e-12);    // ceiling
  EXPECT_NEAR(Exact(w, o, {1, 0, -1}), kSqrt2, 1e-12);   // floor at x = 3.5, before the wall
  EXPECT_NEAR(Exact(w, o, {1, 0, 1}), 1.5 * kSqrt2, 1e-12);
  // A wall hit at an angle: from (1, 1) towards +x+2y reaches y = 4.975 at t = 3.975 * sqrt(5)/2.
  EXPECT_NEAR(Exact(w, {1.0, 1.0, 1.0}, {1, 2, 0}), 3.975 * std::sqrt(5.0) / 2.0, 1e-9);
  // Beyond max_range: no hit.
  EXPECT_EQ(Exact(w, o, {1, 0, 0}, 2.0), 0.0);
}

TEST(ExactCaster, PillarFacesAndCorner) {
  const World w = test::BoxWithPillar();  // x in [3.0, 3.2), y in [2.4, 2.6)
  EXPECT_NEAR(Exact(w, {2.5, 2.5, 1.0}, {1, 0, 0}), 0.5, 1e-9);   // west face
  EXPECT_NEAR(Exact(w, {3.7, 2.5, 1.0}, {-1, 0, 0}), 0.5, 1e-9);  // east face x = 3.2
  EXPECT_NEAR(Exact(w, {3.1, 1.4, 1.0}, {0, 1, 0}), 1.0, 1e-9);   // south face y = 2.4
  EXPECT_NEAR(Exact(w, {3.1, 3.6, 1.0}, {0, -1, 0}), 1.0, 1e-9);  // north face y = 2.6
  // Aimed at the south-west corner (3.0, 2.4) from (2.6, 2.0): 45 degrees, t = 0.4 sqrt 2;
  // and a hair to either side of it.
  for (double e : {0.0, 1e-13, -1e-13, 1e-9, -1e-9})
    EXPECT_NEAR(Exact(w, {2.6, 2.0, 1.0}, {1.0, 1.0 + e, 0.0}), 0.4 * kSqrt2, 1e-6) << e;
  // Along the south face's row: just inside the pillar's row it hits the west face, just
  // outside it passes to the east wall.
  EXPECT_NEAR(Exact(w, {2.5, 2.40001, 1.0}, {1, 0, 0}), 0.5, 1e-9);
  EXPECT_NEAR(Exact(w, {2.5, 2.39999, 1.0}, {1, 0, 0}), 2.475, 1e-9);
}

TEST(ExactCaster, ExactCornerTieInBinaryExactGrid) {
  // Scale 0.5 makes every cell boundary exact in binary, so the ray meets the corner exactly.
  World w = test::Box(20, 0.5);
  test::SetWall(w, 4, 4, 5, 5);  // x, y in [2, 2.5)
  test::SetWall(w, 7, 2, 8, 3);  // x in [3.5, 4), y in [1, 1.5)
  w.Finalize();
  // Diagonal into the corner (2, 2) of the first pillar from (1.25, 1.25): t = 0.75 sqrt 2.
  EXPECT_NEAR(Exact(w, {1.25, 1.25, 1.0}, {1, 1, 0}), 0.75 * kSqrt2, 1e-12);
  // Through the corner (3.5, 1.5) of the second pillar with only a side cell filled: the
  // corner belongs to the wall's closed square, so the ray stops there, t = 0.5 sqrt 2.
  EXPECT_NEAR(Exact(w, {3.0, 1.0, 1.0}, {1, 1, 0}), 0.5 * kSqrt2, 1e-12);
}

TEST(MarchCaster, WithinOneStepOfExact) {
  const World w = test::BoxWithPillar();
  Rng rng(7);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d o(0.5 + 4.0 * rng.Uniform(), 0.5 + 1.5 * rng.Uniform(), 0.2 + 2.0 * rng.Uniform());
    const Vector3d d(rng.Normal(), rng.Normal(), rng.Normal());
    const double e = Exact(w, o, d), m = March(w, o, d);
    if (e == 0.0) continue;
    ++checked;
    // The marcher's first occupied sample is at or past the surface, by less than a step,
    // unless it slipped through a corner; ranges are whole steps.
    EXPECT_NEAR(m / 0.01, std::round(m / 0.01), 1e-6);
    if (m - e > 0.01 + 1e-9) continue;  // a slip, shown in SlipsThroughACorner
    EXPECT_GE(m, e - 1e-9);
    EXPECT_LE(m, e + 0.01 + 1e-9);
  }
  EXPECT_GT(checked, 1900);
}

TEST(MarchCaster, SlipsThroughACorner) {
  // The ray y = 2.901 - (x - 2.5) clips the pillar's south-west corner: it enters the west
  // face at (3.0, 2.401) at t = 0.70711 and leaves through the south face at (3.001, 2.4) at
  // t = 0.70852, a chord of 0.0014 m between the samples t = 0.70 and 0.71. The exact caster stops at t = 0.5 sqrt 2;
  // the marcher misses the pillar and runs on to the east wall x = 4.975 at t = 2.475 sqrt 2.
  const World w = test::BoxWithPillar();
  const Vector3d o(2.5, 2.901, 1.0), d(1, -1, 0);
  EXPECT_NEAR(Exact(w, o, d), 0.5 * kSqrt2, 1e-9);
  EXPECT_NEAR(March(w, o, d), 2.475 * kSqrt2, 0.01);
}

TEST(MarchCaster, SkippingGivesMarchRaysBytes) {
  // The image marcher skips samples in provably free boxes; every ray's range must be
  // MarchRay's, bit for bit: random rays through pillars, a thin wall, a hump, a pit and a
  // voxel object, with 1 cm and 3.7 cm steps; rays grazing the floor (dz = -1e-9, and exactly
  // 0 at a height just above it), axis-parallel rays along cell boundaries, the slip through a
  // corner, and rays from the default apartment's free cells.
  World w = test::BoxWithPillar();
  test::SetWall(w, 30, 150, 90, 153);
  test::SetFloor(w, 20, 20, 60, 60, 0.15f);
  test::SetFloor(w, 150, 20, 180, 180, -0.05f);
  VoxelObject ob;
  ob.nx = 8, ob.ny = 6, ob.nz = 12, ob.voxel = 0.05, ob.position = {1.5, 3.0, 0.0};
  Rng fill(3);
  for (int i = 0; i < 8 * 6 * 12; ++i) ob.filled.push_back(fill.Uniform() < 0.3);
  w.objects.push_back(ob);
  w.Finalize();
  const World flat = test::BoxWithPillar();
  const World apartment = LoadWorldOrDefault("default");
  Rng rng(19);
  long rays = 0, hits = 0;
  for (const World* world : {static_cast<const World*>(&w), &flat, &apartment}) {
    const MarchCaster marcher(*world);
    auto check = [&](const Vector3d& o, const Vector3d& d, double step) {
      const double a = marcher.Cast(o, d, 20.0, step), b = MarchRay(*world, o, d, 20.0, step);
      ASSERT_EQ(a, b) << "o " << o.transpose() << " d " << d.transpose() << " step " << step;
      ++rays, hits += b > 0.0;
    };
    const Eigen::Vector2d lo = world->origin, size = world->Extent();
    for (int i = 0; i < 6000; ++i) {
      const Vector3d o(lo.x() + size.x() * rng.Uniform(), lo.y() + size.y() * rng.Uniform(),
                       0.05 + 2.4 * rng.Uniform());
      const Eigen::Vector2i c = world->CellOf(o.x(), o.y());
      if (world->IsWall(c.x(), c.y()) || o.z() <= world->FloorAt(c.x(), c.y())) continue;
      const Vector3d d = Vector3d(rng.Normal(), rng.Normal(), 0.3 * rng.Normal()).normalized();
      check(o, d, i % 3 ? 0.01 : 0.037);
      // Grazing the floor of o's cell, and axis-parallel along o's cell boundary.
      const double f = world->FloorAt(c.x(), c.y());
      check({o.x(), o.y(), f + 1e-7}, Vector3d(d.x(), d.y(), -1e-9).normalized(), 0.01);
      check({o.x(), o.y(), f + 1e-12}, Vector3d(d.x(), d.y(), 0.0).normalized(), 0.01);
      const Eigen::Vector2d corner = world->CellMin(c.x(), c.y());
      check({corner.x(), o.y(), o.z()}, {0.0, i % 2 ? 1.0 : -1.0, 0.0}, 0.01);
      check({o.x(), corner.y(), o.z()}, {i % 2 ? 1.0 : -1.0, 0.0, 0.0}, 0.01);
    }
  }
  EXPECT_GT(rays, 40000);
  EXPECT_GT(hits, rays * 9 / 10);
  // The corner slip is kept: the fast marcher misses the pillar as MarchRay does.
  const MarchCaster marcher(flat);
  EXPECT_NEAR(marcher.Cast({2.5, 2.901, 1.0}, Vector3d(1, -1, 0).normalized(), 20.0, 0.01),
              2.475 * kSqrt2, 0.01);
}

TEST(ExactCaster, HeightMapStepHumpAndPit) {
  World w = test::Box();
  test::SetFloor(w, 100, 0, 140, 200, 0.2f);    // hump: x in [2.5, 3.5) raised 0.2 m
  test::SetFloor(w, 40, 80, 60, 120, -0.1f);    // pit: x in [1.0, 1.5), y in [2.0, 3.0)
  w.Finalize();
  // Horizontal at z = 0.1 into the step's vertical face at x = 2.5.
  EXPECT_NEAR(Exact(w, {1.5, 2.5, 0.1}, {1, 0, 0}), 1.0, 1e-9);
  // Over the step at z = 0.3: passes to the wall.
  EXPECT_NEAR(Exact(w, {1.5, 2.5, 0.3}, {1, 0, 0}), 3.475, 1e-9);
  const double hump = double(0.2f), pit = double(-0.1f);  // the map stores floats
  // 45 degrees down from z = 1.1: at x = 2.5 the ray is at z = 0.1, under the hump's top: face.
  EXPECT_NEAR(Exact(w, {1.5, 2.5, 1.1}, {1, 0, -1}), 1.0 * kSqrt2, 1e-9);
  // From z = 1.5 it lands on the hump's top z = 0.2 at x = 2.8.
  EXPECT_NEAR(Exact(w, {1.5, 2.5, 1.5}, {1, 0, -1}), (1.5 - hump) * kSqrt2, 1e-9);
  // Into the pit, straight down and at an angle onto its floor z = -0.1.
  EXPECT_NEAR(Exact(w, {1.2, 2.5, 1.0}, {0, 0, -1}), 1.0 - pit, 1e-12);
  EXPECT_NEAR(Exact(w, {0.5, 2.5, 0.55}, {1, 0, -1}), (0.55 - pit) * kSqrt2, 1e-9);  // lands at x = 1.15
  // Looking up at a step from inside the pit: from (1.45, 2.5, -0.05) along +x hits the
  // pit's east edge (the floor at 0 beyond x = 1.5) at t = 0.05.
  EXPECT_NEAR(Exact(w, {1.45, 2.5, -0.05}, {1, 0, 0}), 0.05, 1e-9);
}

TEST(ExactCaster, VoxelObjects) {
  World w = test::Box();
  VoxelObject ob;
  ob.nx = ob.ny = ob.nz = 10;
  ob.voxel = 0.01;
  ob.position = {3.0, 2.0, 0.0};
  ob.filled.assign(1000, 0);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 5; i < 10; ++i) ob.filled[(size_t(k) * 10 + j) * 10 + i] = 1;  // x >= 3.05
  w.objects.push_back(ob);
  w.Finalize();
  EXPECT_NEAR(Exact(w, {2.5, 2.05, 0.05}, {1, 0, 0}), 0.55, 1e-9);
  EXPECT_NEAR(Exact(w, {3.07, 2.05, 1.0}, {0, 0, -1}), 0.9, 1e-9);   // top face z = 0.1
  EXPECT_NEAR(Exact(w, {3.02, 2.05, 1.0}, {0, 0, -1}), 1.0, 1e-9);   // empty half: the floor
  EXPECT_NEAR(Exact(w, {3.5, 2.05, 0.05}, {-1, 0, 0}), 0.4, 1e-9);   // east face x = 3.1
  EXPECT_NEAR(Exact(w, {3.07, 1.5, 0.14}, {0, 1, -0.2}), 0.5 * std::sqrt(1.04), 1e-9);  // south face, descending
}

TEST(ExactCaster, OutsideTheGridIsFilled) {
  const World open = test::Box(100, 0.025, /*border=*/false);  // 2.5 m, no walls at all
  EXPECT_NEAR(Exact(open, {1.0, 1.25, 1.0}, {1, 0, 0}), 1.5, 1e-9);    // grid edge x = 2.5
  EXPECT_NEAR(Exact(open, {1.0, 1.25, 1.0}, {0, -1, 0}), 1.25, 1e-9);  // grid edge y = 0
  EXPECT_EQ(Exact(open, {-1.0, 1.25, 1.0}, {1, 0, 0}), 0.0);           // camera outside
  EXPECT_EQ(Exact(open, {1.0, 1.0, 2.6}, {0, 0, -1}), 0.0);            // camera above ceiling
}

TEST(ExactCaster, MatchesCellByCellReference) {
  World w = test::BoxWithPillar();
  test::SetWall(w, 30, 150, 90, 153);
  test::SetFloor(w, 20, 20, 60, 60, 0.15f);
  test::SetFloor(w, 150, 20, 180, 180, -0.05f);
  VoxelObject ob;
  ob.nx = 8, ob.ny = 6, ob.nz = 12, ob.voxel = 0.05, ob.position = {1.5, 3.0, 0.0};
  Rng fill(3);
  for (int i = 0; i < 8 * 6 * 12; ++i) ob.filled.push_back(fill.Uniform() < 0.3);
  w.objects.push_back(ob);
  w.Finalize();
  const ExactCaster caster(w), accelerated(w, /*accelerate_floor=*/true);
  Rng rng(11);
  for (int i = 0; i < 20000; ++i) {
    const Vector3d o(0.1 + 4.8 * rng.Uniform(), 0.1 + 4.8 * rng.Uniform(), 0.05 + 2.4 * rng.Uniform());
    const Vector3d d = Vector3d(rng.Normal(), rng.Normal(), 0.3 * rng.Normal()).normalized();
    const double a = caster.Cast(o, d, 20.0), b = Reference(w, o, d, 20.0);
    if (a == kNoHit || b == kNoHit) {
      EXPECT_EQ(a, b) << i;
      continue;
    }
    ASSERT_NEAR(a, b, 1e-9) << i << " o " << o.transpose() << " d " << d.transpose();
    ASSERT_NEAR(accelerated.Cast(o, d, 20.0), b, 1e-9) << i;
  }
}

// WalkFloor takes a descending ray whose floor hit lies in the flat square around its band
// entry in one step; WalkFloorCells always walks. Bit for bit the same, on humps, pits, a
// step, the default apartment's smooth hump and pit, with and without the flat-floor
// clearance, for rays of every slope, rays starting in the band, rays aimed at cell
// boundaries and corners (the one-step case refuses them) and every limit t_max.
TEST(ExactCaster, OneStepFloorIsTheWalk) {
  World box = test::BoxWithPillar();
  test::SetFloor(box, 20, 20, 60, 60, 0.15f);
  test::SetFloor(box, 150, 20, 180, 180, -0.05f);
  test::SetFloor(box, 90, 90, 92, 130, 0.02f);
  box.Finalize();
  const World apartment = LoadWorldOrDefault("default");
  long one_step = 0, total = 0;
  for (const World* w : {static_cast<const World*>(&box), &apartment}) {
    const Vector3d extent(w->Extent().x(), w->Extent().y(), 0.0);
    for (bool accelerate : {false, true}) {
      const ExactCaster caster(*w, accelerate);
      Rng rng(accelerate ? 21 : 22);
      for (int i = 0; i < 200000; ++i) {
        Vector3d o(w->origin.x() + extent.x() * rng.Uniform(),
                   w->origin.y() + extent.y() * rng.Uniform(), 0.0);
        const Eigen::Vector2i c = w->CellOf(o.x(), o.y());
        if (w->IsWall(c.x(), c.y())) continue;
        // Heights from inside the floor band to well above it.
        const double f = w->FloorAt(c.x(), c.y());
        o.z() = i % 4 == 0 ? f + 0.1 * rng.Uniform() : f + 2.0 * rng.Uniform() + 1e-6;
        if (i % 7 == 0)
          o.x() = w->origin.x() + w->scale * std::round((o.x() - w->origin.x()) / w->scale);
        Vector3d d(rng.Normal(), rng.Normal(), -std::abs(rng.Normal()) * (i % 3 == 0 ? 0.05 : 1.0));
        if (i % 11 == 0) d.y() = 0.0;  // along a grid row
        if (i % 13 == 0) d.z() = 0.0;  // horizontal
        d.normalize();
        const double t_max = i % 5 == 0 ? 0.5 * rng.Uniform() : 20.0;
        const double a = caster.WalkFloor(o, d, t_max), b = caster.WalkFloorCells(o, d, t_max);
        ASSERT_EQ(a, b) << i << " o " << o.transpose() << " d " << d.transpose();
        ++total;
        one_step += a != kNoHit;
      }
    }
  }
  EXPECT_GT(one_step, total / 4);  // most descending rays hit a floor
}

}  // namespace
}  // namespace ceilsim
