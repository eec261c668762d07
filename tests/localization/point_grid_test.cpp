#include "ceilsim/localization/point_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

// Brute force over the live points: the nearest strictly inside max_distance, ties by slot.
int64_t BruteNearest(const std::vector<Eigen::Vector3d>& p, const std::vector<bool>& live,
                     const Eigen::Vector3d& q, double max_distance, double* d2) {
  int64_t best = -1;
  double bd = max_distance * max_distance;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!live[i]) continue;
    const double d = (p[i] - q).squaredNorm();
    if (d < bd) bd = d, best = int64_t(i);  // ascending slots: the first of equals stays
  }
  if (best >= 0) *d2 = bd;
  return best;
}

std::vector<uint32_t> BruteKNearest(const std::vector<Eigen::Vector3d>& p,
                                    const std::vector<bool>& live, const Eigen::Vector3d& q,
                                    int k) {
  std::vector<std::pair<double, uint32_t>> all;
  for (size_t i = 0; i < p.size(); ++i)
    if (live[i]) all.emplace_back((p[i] - q).squaredNorm(), uint32_t(i));
  std::sort(all.begin(), all.end());
  std::vector<uint32_t> out;
  for (size_t i = 0; i < all.size() && i < size_t(k); ++i) out.push_back(all[i].second);
  return out;
}

TEST(PointGridTest, HandWorkedNearestAndRadius) {
  PointGrid g(0.125);  // binary fractions: the distances below are exact
  g.Set(0, {0.0, 0.0, 0.0});
  g.Set(1, {0.25, 0.0, 0.0});
  g.Set(2, {0.0, 0.5, 0.0});
  double d2 = -1;
  EXPECT_EQ(g.Nearest({0.1875, 0.0, 0.0}, 0.125, &d2), 1);  // 1/16 m from slot 1
  EXPECT_EQ(d2, 1.0 / 256);
  EXPECT_EQ(g.Nearest({0.0, 0.25, 0.0}, 0.25, &d2), -1);  // 0.25 from slots 0 and 2: strict
  EXPECT_EQ(g.Nearest({0.0, 0.25, 0.0}, 0.26, &d2), 0);   // a tie goes to the smaller slot
  EXPECT_EQ(d2, 0.0625);
  EXPECT_EQ(g.Nearest({1.0, 1.0, 1.0}, 0.5, &d2), -1);
  g.Set(0, {1.0, 1.0, 0.9});  // moved across cells
  EXPECT_EQ(g.Nearest({1.0, 1.0, 1.0}, 0.5, &d2), 0);
  EXPECT_NEAR(d2, 0.01, 1e-12);
  g.Remove(0);
  EXPECT_EQ(g.Nearest({1.0, 1.0, 1.0}, 0.5, &d2), -1);
  EXPECT_EQ(g.size(), 2u);
  std::vector<uint32_t> k;
  g.KNearest({0.0, 0.0, 0.0}, 5, &k);
  EXPECT_EQ(k, (std::vector<uint32_t>{1, 2}));  // fewer points than k: all, nearest first
  EXPECT_THROW(PointGrid(0.0), InputError);
}

TEST(PointGridTest, ExactAgainstBruteForceOnRandomCloudsThatMove) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double cell : {0.03, 0.09, 0.4}) {
    PointGrid g(cell);
    std::vector<Eigen::Vector3d> p;
    std::vector<bool> live;
    // A clustered cloud (a sheet and a blob) plus rounding-grid points that sit on cell faces.
    for (int i = 0; i < 1500; ++i) {
      Eigen::Vector3d x(u(rng), u(rng), 0.02 * u(rng));
      if (i % 3 == 0) x = 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      if (i % 7 == 0) x = (x / 0.03).array().round() * 0.03;  // ties and face points
      p.push_back(x);
      live.push_back(true);
      g.Set(uint32_t(i), x);
    }
    for (int round = 0; round < 3; ++round) {
      for (int q = 0; q < 400; ++q) {
        Eigen::Vector3d query(u(rng), u(rng), 0.1 * u(rng));
        if (q % 5 == 0) query = p[size_t(q)];  // on a point
        for (double r : {0.01, 0.05, 0.1, 0.5}) {
          double d2 = -1, e2 = -2;
          const int64_t got = g.Nearest(query, r, &d2);
          const int64_t want = BruteNearest(p, live, query, r, &e2);
          ASSERT_EQ(got, want) << "cell " << cell << " r " << r;
          if (want >= 0) {
            ASSERT_EQ(d2, e2);
          }
        }
        for (int k : {1, 5, 20}) {
          std::vector<uint32_t> got;
          g.KNearest(query, k, &got);
          ASSERT_EQ(got, BruteKNearest(p, live, query, k)) << "cell " << cell << " k " << k;
        }
      }
      // Move a third of the points, remove some, re-add some.
      for (size_t i = 0; i < p.size(); i += 3) {
        if (!live[i]) continue;
        p[i] += 0.05 * Eigen::Vector3d(u(rng), u(rng), u(rng));
        g.Set(uint32_t(i), p[i]);
      }
      for (size_t i = size_t(round); i < p.size(); i += 11) {
        live[i] = !live[i];
        if (live[i])
          g.Set(uint32_t(i), p[i]);
        else
          g.Remove(uint32_t(i));
      }
      ASSERT_EQ(g.size(), size_t(std::count(live.begin(), live.end(), true)));
    }
  }
}

// The storage (blocks of 4 x 4 x 4 cells, each cell's points in one span of a shared pool that
// moves when full): a row of points along x crossing block edges at negative and positive
// coordinates, one cell filled past several span capacities, emptied and refilled.
TEST(PointGridTest, CellsAcrossBlockEdgesAndSpansThatGrowAndShrink) {
  PointGrid g(0.25);  // binary fractions: the distances below are exact
  // Cells x = -5 .. 4 (blocks -2, -1, 0, 1 along x): the point at the centre of each.
  for (int i = 0; i < 10; ++i) g.Set(uint32_t(i), {(i - 5 + 0.5) * 0.25, 0.125, 0.125});
  double d2 = -1;
  // Query on the block edge x = -1 m (cells -5 | -4), 1/8 m from slots 0 and 1: the tie goes
  // to slot 0.
  EXPECT_EQ(g.Nearest({-1.0, 0.125, 0.125}, 0.2, &d2), 0);
  EXPECT_EQ(d2, 1.0 / 64);
  // Just right of x = 0 (cells -1 | 0, blocks -1 | 0): slot 5 at 0.125 - 0.0625.
  EXPECT_EQ(g.Nearest({0.0625, 0.125, 0.125}, 0.2, &d2), 5);
  EXPECT_EQ(d2, 1.0 / 256);
  std::vector<uint32_t> k;
  g.KNearest({0.0, 0.125, 0.125}, 4, &k);  // 0.125 from slots 4, 5; 0.375 from 3, 6
  EXPECT_EQ(k, (std::vector<uint32_t>{4, 5, 3, 6}));
  // 40 more points in cell (0, 0, 0), which then holds 41 (its span grows 4, 8, 16, 32, 64):
  // slot 10 + j at (0.2, 0.125, j / 256), j = 0 .. 39.
  for (int j = 0; j < 40; ++j) g.Set(uint32_t(10 + j), {0.2, 0.125, j / 256.0});
  EXPECT_EQ(g.size(), 50u);
  EXPECT_EQ(g.Nearest({0.2, 0.125, 0.1}, 0.1, &d2), 10 + 26);  // z 26/256 = 0.1015625
  EXPECT_EQ(d2, (26 / 256.0 - 0.1) * (26 / 256.0 - 0.1));
  g.KNearest({0.2, 0.125, 20.5 / 256}, 3, &k);  // j 20 and 21 tie at 0.5/256, then 19 (and 22)
  EXPECT_EQ(k, (std::vector<uint32_t>{30, 31, 29}));
  // All 40 removed again (evens first: each removal moves the cell's last point into the hole).
  for (int j = 0; j < 40; j += 2) g.Remove(uint32_t(10 + j));
  for (int j = 39; j >= 1; j -= 2) g.Remove(uint32_t(10 + j));
  EXPECT_EQ(g.size(), 10u);
  EXPECT_EQ(g.Nearest({0.2, 0.125, 0.1}, 0.1, &d2), 5);  // (0.125, 0.125, 0.125), 0.079 m
  EXPECT_NEAR(d2, 0.075 * 0.075 + 0.025 * 0.025, 1e-15);
  // Refilled: slot 10 comes back, slot 5 moves to another block (x = 1.1 m, cell 4, block 1).
  g.Set(10, {0.2, 0.125, 0.0});
  g.Set(5, {1.1, 0.125, 0.125});
  EXPECT_EQ(g.Nearest({0.2, 0.125, 0.1}, 0.2, &d2), 10);   // 0.1 m (slot 6: 0.177 m)
  EXPECT_EQ(g.Nearest({1.0, 0.125, 0.125}, 0.2, &d2), 5);  // 0.1 m; slots 8 and 9 0.125 m
  EXPECT_NEAR(d2, 0.01, 1e-15);
  EXPECT_TRUE(g.Contains(5));
  g.Remove(5);
  g.Remove(5);  // absent: no-op
  EXPECT_FALSE(g.Contains(5));
  EXPECT_EQ(g.size(), 10u);
}

TEST(PointGridTest, FarPointsAreFoundByExpandingShells) {
  PointGrid g(0.05);
  g.Set(0, {0.0, 0.0, 0.0});
  g.Set(1, {3.0, 0.0, 0.0});
  g.Set(2, {0.0, -2.0, 0.0});
  std::vector<uint32_t> k;
  g.KNearest({1.4, 0.0, 0.0}, 2, &k);
  EXPECT_EQ(k, (std::vector<uint32_t>{0, 1}));  // 1.4 and 1.6 m away, 2.44 m for slot 2
}

}  // namespace
}  // namespace ceilsim::localization
