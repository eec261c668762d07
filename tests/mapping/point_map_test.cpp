#include "ceilsim/mapping/point_map.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/core/random.h"
#include "ceilsim/mapping/critical_distance.h"
#include "synthetic_room.h"

namespace ceilsim {
namespace {

using Eigen::Vector3d;

PointMapOptions NoFilter(PointMapOptions o = {}) {
  o.near_filter = NearFilter::kNone;
  return o;
}

std::vector<Vector3d> RandomCloud(uint64_t seed, int n, double side) {
  Rng rng(seed);
  std::vector<Vector3d> pts;
  for (int i = 0; i < n; ++i)
    pts.push_back({side * rng.Uniform(), side * rng.Uniform(), side * rng.Uniform()});
  return pts;
}

Eigen::Vector3i CellOf(const Vector3d& p, double L) {
  return {int(std::floor(p.x() / L)), int(std::floor(p.y() / L)), int(std::floor(p.z() / L))};
}

// Pairs closer than r: all pairs, or only pairs in the same cell of side L.
size_t CountClosePairs(const std::vector<MapPoint>& pts, double r, bool same_cell_only, double L) {
  size_t close = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j) {
      if (same_cell_only && CellOf(pts[i].position, L) != CellOf(pts[j].position, L)) continue;
      if ((pts[i].position - pts[j].position).norm() <= r) ++close;
    }
  return close;
}

// A brute-force reference of the merge rule with borders on: scan every point.
struct ReferenceMap {
  double r;
  std::vector<Vector3d> pos;
  std::vector<uint64_t> cnt;
  void Insert(Vector3d p) {
    uint64_t c = 1;
    for (;;) {
      double w = double(c);
      Vector3d acc = Vector3d::Zero();
      bool any = false;
      for (size_t i = 0; i < pos.size();) {
        if ((pos[i] - p).squaredNorm() <= r * r) {
          acc += double(cnt[i]) * (pos[i] - p);
          w += double(cnt[i]);
          c += cnt[i];
          pos[i] = pos.back();
          cnt[i] = cnt.back();
          pos.pop_back();
          cnt.pop_back();
          any = true;
        } else {
          ++i;
        }
      }
      if (!any) break;
      p += acc / w;
    }
    pos.push_back(p);
    cnt.push_back(c);
  }
};

TEST(PointMap, MatchesBruteForceReference) {
  for (int n : {0, 2, 5}) {
    PointMapOptions o = NoFilter();
    o.search_subdivision = n;
    PointMap map(o);
    ReferenceMap ref{o.threshold, {}, {}};
    for (const Vector3d& p : RandomCloud(3, 6000, 0.6)) {
      map.Insert(p);
      ref.Insert(p);
    }
    ASSERT_EQ(map.NumPoints(), ref.pos.size()) << "subdivision " << n;
    // Every reference point has a map point with the same count at (nearly) the same place.
    const std::vector<MapPoint> pts = map.Points();
    uint64_t total = 0;
    for (size_t i = 0; i < ref.pos.size(); ++i) {
      double best = 1e9;
      uint32_t count = 0;
      for (const MapPoint& q : pts)
        if ((q.position - ref.pos[i]).norm() < best)
          best = (q.position - ref.pos[i]).norm(), count = q.count;
      EXPECT_LT(best, 1e-9);
      EXPECT_EQ(count, ref.cnt[i]);
      total += ref.cnt[i];
    }
    EXPECT_EQ(total, 6000u);
  }
}

TEST(PointMap, NoTwoPointsWithinRWithBordersOn) {
  PointMap map(NoFilter());
  for (const Vector3d& p : RandomCloud(11, 20000, 0.5)) map.Insert(p);
  const std::vector<MapPoint> pts = map.Points();
  EXPECT_GT(pts.size(), 1000u);
  EXPECT_EQ(CountClosePairs(pts, 0.02, false, 0.1), 0u);
}

TEST(PointMap, NoTwoPointsOfACellWithinRWithBordersOff) {
  PointMapOptions o = NoFilter();
  o.merge_across_borders = false;
  PointMap map(o);
  for (const Vector3d& p : RandomCloud(12, 20000, 0.5)) map.Insert(p);
  const std::vector<MapPoint> pts = map.Points();
  EXPECT_EQ(CountClosePairs(pts, 0.02, true, 0.1), 0u);
  // Across cell borders close pairs remain: that is what merge_across_borders fixes.
  EXPECT_GT(CountClosePairs(pts, 0.02, false, 0.1), 100u);
}

// Without remerge (the report) the averaged point can land within r of another point.
TEST(PointMap, WithoutRemergeAveragesCanLandWithinR) {
  PointMapOptions o = NoFilter();
  o.remerge = false;
  PointMap map(o);
  for (const Vector3d& p : RandomCloud(12, 20000, 0.5)) map.Insert(p);
  EXPECT_GT(CountClosePairs(map.Points(), 0.02, false, 0.1), 0u);
  // Hand-built, r = 0.02: a = (-0.009, 0, 0) and s = (0, 0.018, 0) are 0.02012 apart; p =
  // (0.009, 0, 0) is 0.018 from a and 0.02012 from s, so p merges with a only, at (0, 0, 0),
  // which is 0.018 from s. The report leaves the pair; remerge folds s in: one point.
  for (bool remerge : {false, true}) {
    o.remerge = remerge;
    PointMap m2(o);
    const Vector3d c(0.05, 0.05, 0.05);
    m2.Insert(c + Vector3d(-0.009, 0, 0));
    m2.Insert(c + Vector3d(0, 0.018, 0));
    EXPECT_EQ(m2.NumPoints(), 2u);
    m2.Insert(c + Vector3d(0.009, 0, 0));
    ASSERT_EQ(m2.NumPoints(), remerge ? 1u : 2u);
    if (remerge) {
      EXPECT_NEAR((m2.Points()[0].position - (c + Vector3d(0, 0.006, 0))).norm(), 0.0, 1e-15);
      EXPECT_EQ(m2.Points()[0].count, 3u);
    }
  }
}

TEST(PointMap, SameFrameTenTimesKeepsTheCount) {
  const testing::SyntheticRoom room;
  CameraIntrinsics K;  // 320 x 240, 60 degrees
  const Pose pose = testing::WalkPoses()[3];
  const std::vector<Vector3d> pts = BackProject(room.Render(K, pose));
  ASSERT_GT(pts.size(), 70000u);
  for (const PointMapOptions& base : {PointMapOptions{}, PointMapOptions::Plain()}) {
    for (NearFilter nf : {NearFilter::kNone, NearFilter::kPreaverage}) {
      PointMapOptions o = base;
      o.near_filter = nf;
      PointMap map(o);
      const InsertStats first = map.InsertFrame(pts, pose.ToIsometry(), K);
      EXPECT_EQ(first.received, pts.size());
      EXPECT_EQ(first.inserted_new + first.merged + first.invalid,
                nf == NearFilter::kNone ? pts.size() : pts.size() - first.near + first.preaveraged);
      const size_t once = map.NumPoints();
      size_t ninth = 0;
      for (int i = 1; i < 10; ++i) {
        ninth = map.NumPoints();
        map.InsertFrame(pts, pose.ToIsometry(), K);
      }
      const double n = double(map.NumPoints());
      // Re-observing never grows the map by more than 5 %.
      EXPECT_LE(n, 1.05 * double(once)) << "weighted " << o.weighted << " " << ToString(nf);
      // It shrinks a little: a pixel within r of two neighbouring points merges them, until
      // every pixel sees at most one (docs/mapping.md "Re-observation"). Measured: 5.7 %
      // (weighted, no filter), 19.6 % (weighted, preaverage: its first pass is finer),
      // 12 % and 10 % (plain, which also oscillates by about 4 % from pass to pass).
      const double shrink_bound = nf == NearFilter::kPreaverage ? 0.22 : (o.weighted ? 0.07 : 0.14);
      EXPECT_GE(n, (1.0 - shrink_bound) * double(once))
          << "weighted " << o.weighted << " " << ToString(nf);
      // Weighted maps settle: the 10th pass changes the count by under 0.5 %.
      if (o.weighted) {
        EXPECT_NEAR(n, double(ninth), 0.005 * n);
      }
    }
  }
}

// Weighted: the merged position is the arithmetic mean of every observation.
TEST(PointMap, WeightedMeanIsTheTrueMean) {
  PointMap map(NoFilter());
  const Vector3d c(1.234, -2.345, 0.351);  // inside cell (12, -24, 3)
  Rng rng(5);
  Vector3d sum = Vector3d::Zero();
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    // Within 0.009 of c per axis: any two are within 0.0156 < r, so all merge into one.
    const Vector3d p =
        c + 0.009 * Vector3d(2 * rng.Uniform() - 1, 2 * rng.Uniform() - 1, 2 * rng.Uniform() - 1);
    sum += p;
    map.Insert(p);
  }
  const std::vector<MapPoint> pts = map.Points();
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].count, uint32_t(n));
  EXPECT_NEAR((pts[0].position - sum / n).norm(), 0.0, 1e-12);
  // Weighted insertions count as that many observations.
  map.Insert(c + Vector3d(0.001, 0, 0), 100);
  const Vector3d expected = (sum + 100.0 * (c + Vector3d(0.001, 0, 0))) / (n + 100);
  EXPECT_NEAR((map.Points()[0].position - expected).norm(), 0.0, 1e-12);
  EXPECT_EQ(map.Points()[0].count, uint32_t(n + 100));
}

// Hand-worked, r = 0.02, in one cell: a = 0.03, b = 0.04 merge to 0.035; c = 0.05 is 0.015
// from it. The report (unweighted) gives (0.035 + 0.05) / 2 = 0.0425; weighted gives the
// mean of the three, 0.04.
TEST(PointMap, UnweightedMatchesTheReportHandExample) {
  const Vector3d off(0.0, 0.05, 0.05);
  for (bool weighted : {false, true}) {
    PointMapOptions o = PointMapOptions::Plain();
    o.weighted = weighted;
    PointMap map(o);
    EXPECT_EQ(map.Insert(off + Vector3d(0.03, 0, 0)), InsertOutcome::kNew);
    EXPECT_EQ(map.Insert(off + Vector3d(0.04, 0, 0)), InsertOutcome::kMerged);
    EXPECT_NEAR(map.Points()[0].position.x(), 0.035, 1e-15);
    EXPECT_EQ(map.Insert(off + Vector3d(0.05, 0, 0)), InsertOutcome::kMerged);
    ASSERT_EQ(map.NumPoints(), 1u);
    EXPECT_NEAR(map.Points()[0].position.x(), weighted ? 0.04 : 0.0425, 1e-15);
    EXPECT_EQ(map.Points()[0].count, 3u);
    // d = 0.025 > r from 0.0425 / 0.04: a new point.
    EXPECT_EQ(map.Insert(off + Vector3d(weighted ? 0.065 : 0.0675, 0, 0)), InsertOutcome::kNew);
    EXPECT_EQ(map.NumPoints(), 2u);
  }
}

// Two points 2 mm apart straddling the border x = 0.1: kept apart with borders off, merged
// at 0.1 with borders on.
TEST(PointMap, MergeAcrossBorders) {
  for (bool across : {false, true}) {
    PointMapOptions o = NoFilter();
    o.merge_across_borders = across;
    PointMap map(o);
    map.Insert({0.099, 0.05, 0.05});
    map.Insert({0.101, 0.05, 0.05});
    ASSERT_EQ(map.NumPoints(), across ? 1u : 2u);
    EXPECT_EQ(map.NumCells(), across ? 1u : 2u);
    if (across) {
      EXPECT_NEAR(map.Points()[0].position.x(), 0.1, 1e-15);
    }
  }
}

// A 4 x 1 camera: f = sqrt(12), d_c = 3.5 r = 0.07 m. Four near points (ranges 0.05..0.054),
// three in one r-voxel of the body frame, and two far points.
TEST(PointMap, NearFilterDropVersusPreaverage) {
  CameraIntrinsics K;
  K.width = 4;
  K.height = 1;
  K.min_range = 0.0;
  const std::vector<Vector3d> body = {{0.050, 0.001, 0.001}, {1.0, 0.0, 0.0},
                                      {0.051, 0.002, 0.001}, {0.052, 0.003, 0.004},
                                      {0.04, -0.03, 0.0},    {2.0, 0.5, 0.0}};
  Pose pose;
  pose.position = {10.0, -3.0, 1.0};
  pose.yaw = Deg2Rad(90.0);
  const Eigen::Isometry3d T = pose.ToIsometry();
  auto run = [&](NearFilter f) {
    PointMapOptions o;
    o.near_filter = f;
    PointMap map(o);
    const InsertStats s = map.InsertFrame(body, T, K);
    EXPECT_NEAR(s.critical_distance, 0.07, 1e-12);
    EXPECT_EQ(s.received, 6u);
    EXPECT_EQ(s.near, 4u);
    return std::pair{s, map.Points()};
  };
  const auto [drop, drop_pts] = run(NearFilter::kDrop);
  EXPECT_EQ(drop.dropped, 4u);
  EXPECT_EQ(drop.inserted_new, 2u);
  EXPECT_EQ(drop_pts.size(), 2u);

  const auto [pre, pre_pts] = run(NearFilter::kPreaverage);
  EXPECT_EQ(pre.dropped, 0u);
  EXPECT_EQ(pre.preaveraged, 2u);  // voxels (2, 0, 0) and (2, -2, 0) of side 0.02
  EXPECT_EQ(pre.inserted_new, 4u);
  ASSERT_EQ(pre_pts.size(), 4u);
  uint32_t total = 0;
  bool found_triple = false;
  const Vector3d triple = T * Vector3d(0.051, 0.002, 0.002);
  for (const MapPoint& p : pre_pts) {
    total += p.count;
    if (p.count == 3) {
      found_triple = true;
      EXPECT_NEAR((p.position - triple).norm(), 0.0, 1e-12);
    }
  }
  EXPECT_TRUE(found_triple);
  EXPECT_EQ(total, 6u);

  const auto [none, none_pts] = run(NearFilter::kNone);
  EXPECT_EQ(none.inserted_new + none.merged, 6u);
  EXPECT_EQ(none_pts.size(), 4u);  // the three near neighbours merge in the map instead
}

// Hand-built: cell (0,0,0) holds 3 points 4 cm apart, cells (1,0,0) and (0,2,0) one each,
// cell (-1,0,0) two: histogram [0, 2, 1, 1].
TEST(PointMap, StatisticsHistogram) {
  PointMap map(NoFilter());
  for (const Vector3d& p : std::vector<Vector3d>{{0.01, 0.05, 0.05},
                                                 {0.05, 0.05, 0.05},
                                                 {0.09, 0.05, 0.05},
                                                 {0.15, 0.05, 0.05},
                                                 {0.05, 0.25, 0.05},
                                                 {-0.05, 0.02, 0.05},
                                                 {-0.05, 0.08, 0.05}})
    map.Insert(p);
  const MapStatistics s = map.Statistics();
  EXPECT_EQ(s.points, 7u);
  EXPECT_EQ(s.cells, 4u);
  EXPECT_EQ(s.points_per_cell, (std::vector<size_t>{0, 2, 1, 1}));
  EXPECT_EQ(s.bytes, map.Bytes());
  // 7 records of 32 bytes at least, plus two tables of 16 slots of 16 bytes.
  EXPECT_GE(s.bytes, 7 * 32 + 2 * 16 * 16u);
  map.Clear();
  EXPECT_EQ(map.NumPoints(), 0u);
  EXPECT_EQ(map.NumCells(), 0u);
}

// A point merged out of its cell empties it: the cell is no longer counted.
TEST(PointMap, CellsThatLoseTheirLastPointAreRemoved) {
  PointMap map(NoFilter());
  map.Insert({0.105, 0.05, 0.05}, 1);   // cell 1
  map.Insert({0.095, 0.05, 0.05}, 10);  // cell 0, weight 10: the mean 0.09591 lies in cell 0
  EXPECT_EQ(map.NumPoints(), 1u);
  EXPECT_EQ(map.NumCells(), 1u);
  EXPECT_EQ(map.Statistics().points_per_cell, (std::vector<size_t>{0, 1}));
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".ply";
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(PointMap, PlyRoundTripsAndIsDeterministic) {
  const testing::SyntheticRoom room;
  CameraIntrinsics K;
  const std::vector<Pose> poses = testing::WalkPoses(3);
  auto build = [&] {
    PointMap map;
    for (const Pose& p : poses) map.InsertFrame(BackProject(room.Render(K, p)), p.ToIsometry(), K);
    return map;
  };
  const PointMap a = build(), b = build();
  const PointCloud cloud = a.ToCloud();
  ASSERT_EQ(cloud.points.size(), a.NumPoints());
  const std::string pa = TempPath("map_a"), pb = TempPath("map_b");
  WritePly(pa, cloud);
  WritePly(pb, b.ToCloud());
  EXPECT_EQ(ReadAll(pa), ReadAll(pb));
  const PointCloud back = ReadPly(pa);
  ASSERT_EQ(back.points.size(), cloud.points.size());
  ASSERT_EQ(back.counts, cloud.counts);
  for (size_t i = 0; i < back.points.size(); ++i)
    ASSERT_NEAR((back.points[i] - cloud.points[i]).norm(), 0.0, 1e-6);  // float storage
  std::remove(pa.c_str());
  std::remove(pb.c_str());
  // Points() is sorted by cell: the cells of consecutive points never go backwards.
  const std::vector<MapPoint> pts = a.Points();
  for (size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector3i c0 = CellOf(pts[i - 1].position, 0.1), c1 = CellOf(pts[i].position, 0.1);
    ASSERT_LE(PackCellKey(c0), PackCellKey(c1)) << i;
  }
}

TEST(PointMap, InvalidPointsAreCountedNotInserted) {
  PointMap map;
  CameraIntrinsics K;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const InsertStats s =
      map.InsertFrame({{nan, 0, 0}, {1.0, 0, 0}, {1e12, 0, 0}}, Eigen::Isometry3d::Identity(), K);
  EXPECT_EQ(s.invalid, 2u);
  EXPECT_EQ(s.inserted_new, 1u);
  EXPECT_EQ(map.NumPoints(), 1u);
  CameraIntrinsics bad;
  bad.width = 0;
  EXPECT_THROW(map.InsertFrame({{1, 0, 0}}, Eigen::Isometry3d::Identity(), bad), InputError);
}

void ExpectInvalid(const PointMapOptions& o, const std::string& needle) {
  try {
    PointMap map(o);
    ADD_FAILURE() << "no throw for " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(PointMapOptions, InvalidOptionsThrowNamingTheField) {
  PointMapOptions o;
  o.cell_size = 0.0;
  ExpectInvalid(o, "cell_size = 0");
  o.cell_size = -1.0;
  ExpectInvalid(o, "cell_size = -1");
  o.cell_size = std::numeric_limits<double>::infinity();
  ExpectInvalid(o, "cell_size = inf");
  o = {};
  o.threshold = 0.0;
  ExpectInvalid(o, "threshold = 0");
  o.threshold = 0.2;  // > L = 0.1
  ExpectInvalid(o, "threshold = 0.2");
  o = {};
  o.search_subdivision = -1;
  ExpectInvalid(o, "search_subdivision = -1");
  o.search_subdivision = 65;
  ExpectInvalid(o, "search_subdivision = 65");
  o = {};
  o.near_filter = static_cast<NearFilter>(7);
  ExpectInvalid(o, "near_filter = 7");
  EXPECT_THROW(ParseNearFilter("median", "cli"), InputError);
  EXPECT_EQ(ParseNearFilter("preaverage", "cli"), NearFilter::kPreaverage);
  EXPECT_EQ(std::string(ToString(NearFilter::kDrop)), "drop");
  // r = L is allowed; automatic subdivision: L / n >= 4 r.
  o = {};
  o.threshold = o.cell_size;
  EXPECT_NO_THROW(PointMap{o});
  EXPECT_EQ(o.ResolvedSubdivision(), 1);
  EXPECT_EQ(PointMapOptions{}.ResolvedSubdivision(), 1);
  o = {};
  o.cell_size = 1.0;  // 1 / 0.08 = 12.5
  EXPECT_EQ(o.ResolvedSubdivision(), 12);
}

}  // namespace
}  // namespace ceilsim
