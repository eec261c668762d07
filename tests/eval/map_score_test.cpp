#include <gtest/gtest.h>

#include "ceilsim/eval/map_score.h"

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

TEST(Completeness, ShareOfSamplesNearTheMap) {
  const std::vector<Eigen::Vector3d> samples = {{0, 0, 0}, {1, 0, 0}, {5, 5, 5}, {-0.05, -0.05, 0}};
  const std::vector<Eigen::Vector3d> map = {{0.05, 0, 0}, {1, 0.3, 0}, {-0.1, -0.1, 0}};
  // (0,0,0): 5 cm; (1,0,0): 30 cm; (5,5,5): far; (-0.05,-0.05,0): 7.1 cm across a voxel border.
  EXPECT_DOUBLE_EQ(Completeness(samples, map, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(Completeness(samples, map, 0.3), 0.75);
  EXPECT_DOUBLE_EQ(Completeness(samples, {}, 0.1), 0.0);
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
