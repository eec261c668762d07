#include "ceilsim/eval/map_score.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace ceilsim::eval {
namespace {

World EmptyRoom(int cells, double scale) {
  World w;
  w.cols = w.rows = cells;
  w.scale = scale;
  w.wall.assign(size_t(cells) * cells, 0);
  w.Finalize();
  return w;
}

TEST(MapAccuracy, DistancesToKnownSurfaces) {
  const World w = EmptyRoom(40, 0.1);  // 4 m x 4 m, floor 0, ceiling 2.5
  const std::vector<Eigen::Vector3d> pts = {{0.1, 2.0, 1.25}, {2.0, 2.0, 0.2}, {2.0, 2.0, 2.45}};
  const MapAccuracyResult r = MapAccuracy(w, pts);
  EXPECT_EQ(r.count, 3u);
  EXPECT_NEAR(r.mean, (0.1 + 0.2 + 0.05) / 3.0, 1e-9);
  EXPECT_NEAR(r.max, 0.2, 1e-9);
  EXPECT_NEAR(r.rmse, std::sqrt((0.01 + 0.04 + 0.0025) / 3.0), 1e-9);
  // The room centre is 1.25 m from everything: capped at max_search.
  EXPECT_NEAR(MapAccuracy(w, {{2.0, 2.0, 1.25}}, 0.5).max, 0.5, 1e-12);
}

TEST(MapAccuracy, SurfaceDistancesAreTheSameBytesForAnyThreadCount) {
  const World w = EmptyRoom(40, 0.1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 10000; ++i)  // more than two chunks of 4096
    pts.push_back({0.013 * (i % 300), 0.0041 * (i % 977), 0.00025 * i});
  const std::vector<double> one = SurfaceDistances(w, pts, 0.5, 1);
  ASSERT_EQ(one.size(), pts.size());
  for (size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(one[i], w.SurfaceDistance(pts[i], 0.5)) << i;
  for (const int threads : {2, 3, 0})
    EXPECT_EQ(SurfaceDistances(w, pts, 0.5, threads), one) << threads;
}

TEST(MapAccuracy, PercentilesAreTheRanksOfTheSortedDistances) {
  // p95 / p99 = the ceil(p n)-th smallest distance (1-based). Hand case: 1..20 in a shuffled
  // order: ceil(0.95 * 20) = 19, ceil(0.99 * 20) = 20.
  std::vector<double> d;
  for (int i = 1; i <= 20; ++i) d.push_back(double((i * 7) % 20 + 1));
  MapAccuracyResult r = SummarizeDistances(d);
  EXPECT_EQ(r.p95, 19.0);
  EXPECT_EQ(r.p99, 20.0);
  EXPECT_EQ(r.max, 20.0);
  EXPECT_EQ(r.mean, 10.5);
  r = SummarizeDistances({0.25});  // one value: every rank is it
  EXPECT_EQ(r.p95, 0.25);
  EXPECT_EQ(r.p99, 0.25);
  // Against a full sort on random data with many ties, sizes 2 to 5000.
  std::mt19937 rng(7);
  for (const size_t n : {2u, 3u, 19u, 20u, 21u, 100u, 101u, 4999u, 5000u}) {
    std::vector<double> v(n);
    for (double& x : v) x = double(rng() % 97) * 0.001;
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const MapAccuracyResult s = SummarizeDistances(v);
    EXPECT_EQ(s.p95, sorted[size_t(std::ceil(0.95 * double(n))) - 1]) << n;
    EXPECT_EQ(s.p99, sorted[size_t(std::ceil(0.99 * double(n))) - 1]) << n;
  }
}

TEST(Completeness, ShareOfSamplesNearTheMap) {
  const std::vector<Eigen::Vector3d> samples = {{0, 0, 0}, {1, 0, 0}, {5, 5, 5}, {-0.05, -0.05, 0}};
  const std::vector<Eigen::Vector3d> map = {{0.05, 0, 0}, {1, 0.3, 0}, {-0.1, -0.1, 0}};
  // (0,0,0): 5 cm; (1,0,0): 30 cm; (5,5,5): far; (-0.05,-0.05,0): 7.1 cm across a voxel border.
  EXPECT_DOUBLE_EQ(Completeness(samples, map, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(Completeness(samples, map, 0.3), 0.75);
  EXPECT_DOUBLE_EQ(Completeness(samples, {}, 0.1), 0.0);
}

TEST(Completeness, EqualsTheBruteForceCountForAnyThreadCount) {
  // 3000 samples and 2500 map points in a 1 m cube around the origin (negative coordinates,
  // voxel borders), 1/8 of the samples exactly `distance` from a map point along an axis
  // (0.0625 and binary-exact coordinates: the squared distance equals d^2 exactly, which
  // counts): the share is the brute-force count over every pair, for 1, 2 and 5 threads.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  const double d = 0.0625;
  std::vector<Eigen::Vector3d> map, samples;
  for (int i = 0; i < 2500; ++i) map.emplace_back(unit(rng), unit(rng), unit(rng));
  for (int i = 0; i < 3000; ++i) {
    if (i % 8 == 0) {
      const Eigen::Vector3d p(std::round(unit(rng) * 64) / 64, std::round(unit(rng) * 64) / 64,
                              std::round(unit(rng) * 64) / 64);
      map.push_back(p);
      samples.push_back(p + Eigen::Vector3d(0, 0, d));
    } else {
      samples.emplace_back(unit(rng), unit(rng), unit(rng));
    }
  }
  size_t covered = 0;
  for (const Eigen::Vector3d& s : samples) {
    bool near = false;
    for (const Eigen::Vector3d& m : map) near = near || (m - s).squaredNorm() <= d * d;
    covered += near;
  }
  ASSERT_GT(covered, 375u);  // more than the exact-distance ones
  ASSERT_LT(covered, 3000u);
  for (int threads : {1, 2, 5})
    EXPECT_EQ(Completeness(samples, map, d, threads), double(covered) / 3000.0) << threads;
}

TEST(SampleTrueSurface, CountsAndLiesOnTheSurface) {
  const World w = EmptyRoom(2, 0.5);  // 1 m x 1 m, 2.5 m high
  const auto s = SampleTrueSurface(w, 0.5);
  // 4 cells x (floor + ceiling) + 8 wall faces x 5 heights.
  EXPECT_EQ(s.size(), 8u + 40u);
  EXPECT_NEAR(MapAccuracy(w, s).max, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(Completeness(s, s, 0.01), 1.0);
}

}  // namespace
}  // namespace ceilsim::eval
