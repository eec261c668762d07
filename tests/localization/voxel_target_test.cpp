#include "ceilsim/localization/voxel_target.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "ceilsim/core/error.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/target_index.h"
#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim::localization {
namespace {

constexpr double kVoxel = 0.03;

VoxelObservation Obs(const Eigen::Vector3d& p, double weight = 1.0, double count = 1.0) {
  VoxelObservation o;
  o.key = PackedVoxelKey(p, kVoxel);
  o.point = p;
  o.weight = weight;
  o.count = count;
  o.noise_variance = 1e-6;
  return o;
}

// Voxel centres of the plane z = z0 over [0, n) x [0, n) voxels.
std::vector<VoxelObservation> Floor(int n, double z0) {
  std::vector<VoxelObservation> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.push_back(Obs({kVoxel * (i + 0.5), kVoxel * (j + 0.5), z0}));
  return out;
}

TEST(VoxelTargetTest, CentroidsAreWeightedMeansOfTheObservations) {
  VoxelTarget t;
  t.Integrate({Obs({0.01, 0.01, 0.01}, 1.0)});
  t.Integrate({Obs({0.02, 0.01, 0.01}, 3.0)});  // the same voxel
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t.centroids()[0].x(), (0.01 * 1 + 0.02 * 3) / 4.0, 1e-15);
  EXPECT_EQ(t.timing().created, 0u);
  EXPECT_EQ(t.timing().touched, 1u);
}

TEST(VoxelTargetTest, APlaneGetsVerticalNormalsAndStaysOnIt) {
  VoxelTarget t;
  t.Integrate(Floor(10, 1.005));
  ASSERT_EQ(t.size(), 100u);
  ASSERT_TRUE(t.has_normals());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(std::abs(t.normals()[i].z()), 1.0, 1e-12) << i;
    EXPECT_NEAR(t.points()[i].z(), 1.005, 1e-12);
  }
  double d2 = 0;
  const int64_t j = t.Nearest({0.045, 0.045, 1.055}, 0.1, &d2);  // above voxel (1, 1)
  ASSERT_EQ(j, 11);
  EXPECT_NEAR(d2, 0.05 * 0.05, 1e-12);
  EXPECT_EQ(t.Nearest({0.045, 0.045, 1.055}, 0.05, &d2), -1);  // strictly closer only
}

TEST(VoxelTargetTest, SheetsAVoxelApartAreProjectedOntoOneSurface) {
  // A checkerboard of centroids 4 mm above and below z = 1 (a noisy surface's voxel sheets):
  // each point moves to its neighbourhood's mean plane, within the neighbourhood's imbalance.
  std::vector<VoxelObservation> obs;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      obs.push_back(Obs({kVoxel * (i + 0.5), kVoxel * (j + 0.5), (i + j) % 2 ? 1.004 : 0.996}));
  VoxelTargetOptions o;
  o.max_surface_variation = 0.0;
  VoxelTarget t(o);
  t.Integrate(obs);
  // Interior voxels (their 20 neighbours around them): within 1 mm of z = 1 instead of 4 mm.
  for (int i = 3; i < 9; ++i)
    for (int j = 3; j < 9; ++j) EXPECT_NEAR(t.points()[size_t(i * 12 + j)].z(), 1.0, 1e-3);
  o.project_to_surface = false;
  VoxelTarget raw(o);
  raw.Integrate(obs);
  EXPECT_NEAR(raw.points()[5 * 12 + 5].z(), 0.996, 1e-12);
}

TEST(VoxelTargetTest, ACreaseGetsNoNormal) {
  // A floor z = 0 meeting a wall x = -1 mm (both 10 x 10 voxels). The 20 nearest centroids of
  // floor voxels 1, 2 and 3 columns from the join (x = 0.015, 0.045, 0.075) have surface
  // variations 0.0556, 0.0317 and 0 (worked out with numpy's eigvalsh, less the 1e-6 m^2 noise):
  // with a threshold of 0.03 the first two are creases, the third a plane.
  std::vector<VoxelObservation> obs;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      obs.push_back(Obs({kVoxel * (i + 0.5), kVoxel * (j + 0.5), 0.0}));
      obs.push_back(Obs({-0.001, kVoxel * (j + 0.5), kVoxel * (i + 0.5)}));
    }
  VoxelTargetOptions o;
  o.max_surface_variation = 0.03;
  VoxelTarget t(o);
  t.Integrate(obs);
  const size_t row = 3;  // y = 0.105, away from the open ends
  const auto floor_voxel = [&](size_t i) { return 2 * (i * 10 + row); };
  EXPECT_TRUE(t.normals()[floor_voxel(0)].isZero());
  EXPECT_TRUE(t.normals()[floor_voxel(1)].isZero());
  EXPECT_NEAR(std::abs(t.normals()[floor_voxel(2)].z()), 1.0, 1e-12);
  EXPECT_EQ(t.points()[floor_voxel(0)], t.centroids()[floor_voxel(0)]);  // not projected
  o.max_surface_variation = 0.06;  // above 0.0556: a (tilted) plane
  VoxelTarget loose(o);
  loose.Integrate(obs);
  EXPECT_FALSE(loose.normals()[floor_voxel(0)].isZero());
}

TEST(VoxelTargetTest, PlanesAreEstimatedAgainOnlyWhenObservationsDoubled) {
  VoxelTarget t;  // refresh_growth 2
  const std::vector<VoxelObservation> once = Floor(4, 0.0);
  t.Integrate(once);
  EXPECT_EQ(t.timing().refreshed, 16u);  // new
  t.Integrate(once);
  EXPECT_EQ(t.timing().refreshed, 16u);  // 2 >= 2 * 1
  t.Integrate(once);
  EXPECT_EQ(t.timing().refreshed, 0u);  // 3 < 2 * 2
  t.Integrate(once);
  EXPECT_EQ(t.timing().refreshed, 16u);  // 4 >= 2 * 2
  t.Integrate({Obs({0.015, 0.015, 0.0}, 1.0, 3.0)});
  EXPECT_EQ(t.timing().refreshed, 0u);  // 7 < 2 * 4
  t.Integrate({Obs({0.015, 0.015, 0.0}, 1.0, 1.0)});
  EXPECT_EQ(t.timing().touched, 1u);
  EXPECT_EQ(t.timing().refreshed, 1u);  // 8 >= 2 * 4
}

TEST(VoxelTargetTest, SameBytesForAnyThreadCount) {
  std::vector<VoxelObservation> obs;
  for (int i = 0; i < 3000; ++i) {
    const double a = 0.002 * i;
    obs.push_back(Obs({std::cos(a) * 2.0, std::sin(a) * 2.0, 0.3 + 0.0007 * (i % 1500)}));
  }
  VoxelTargetOptions o1, o2;
  o1.threads = 1;
  o2.threads = 2;
  VoxelTarget a(o1), b(o2);
  for (int f = 0; f < 3; ++f) {
    a.Integrate(obs);
    b.Integrate(obs);
  }
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points()[i], b.points()[i]);
    ASSERT_EQ(a.normals()[i], b.normals()[i]);
  }
}

TEST(VoxelTargetTest, RegistersAShiftedScanOfABox) {
  // Floor, two walls and a pillar face: 2 x 2 m, sampled at voxel centres.
  std::vector<VoxelObservation> obs;
  std::vector<Eigen::Vector3d> scan;
  for (int i = 0; i < 66; ++i)
    for (int j = 0; j < 66; ++j) {
      const double a = kVoxel * (i + 0.5), b = kVoxel * (j + 0.5);
      for (const Eigen::Vector3d& p :
           {Eigen::Vector3d(a, b, 0.0), Eigen::Vector3d(0.0, a, b), Eigen::Vector3d(a, 0.0, b)}) {
        obs.push_back(Obs(p));
        // Away from the box's edges, where voxels on a crease have no normal.
        if ((i + j) % 3 == 0 && i >= 5 && j >= 5) scan.push_back(p);
      }
    }
  VoxelTarget t;
  t.Integrate(obs);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() << 0.02, -0.03, 0.01;
  std::vector<Eigen::Vector3d> moved;
  for (const Eigen::Vector3d& p : scan) moved.push_back(truth.inverse() * p);
  const RegistrationResult r = Register(moved, t, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR((r.pose.translation() - truth.translation()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(Eigen::AngleAxisd(r.pose.linear()).angle(), 0.0, 1e-6);
}

TEST(VoxelTargetTest, SeenVoxelsTakeNewObservationsOnlyEveryUpdateEveryFrames) {
  // update_every 3: frame 1 creates voxel 0 at x = 0.01 (new voxels enter at once); frame 2
  // observes it at 0.02 (weight 3) and creates voxel 1; voxel 0 keeps 0.01 until frame 3, then
  // moves to the weighted mean (0.01 + 3 * 0.02) / 4 = 0.0175. Frame 4 observes it at 0.0175
  // again: unchanged until frame 6. One or two voxels have no plane (PcaNormal needs three), so
  // each target point is its centroid.
  VoxelTargetOptions o;
  o.update_every = 3;
  VoxelTarget t(o);
  t.Integrate({Obs({0.01, 0.01, 0.01})});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t.points()[0].x(), 0.01);
  t.Integrate({Obs({0.02, 0.01, 0.01}, 3.0), Obs({0.5, 0.01, 0.01})});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.points()[0].x(), 0.01);  // deferred
  EXPECT_EQ(t.points()[1].x(), 0.5);   // new: at once
  EXPECT_EQ(t.timing().touched, 1u);
  double d2 = 0.0;
  EXPECT_EQ(t.Nearest({0.01, 0.01, 0.01}, 0.001, &d2), 0);  // the search sees the old place
  t.Integrate({});
  EXPECT_NEAR(t.points()[0].x(), 0.0175, 1e-15);
  EXPECT_EQ(t.timing().touched, 1u);
  EXPECT_EQ(t.Nearest({0.0175, 0.01, 0.01}, 0.001, &d2), 0);
  t.Integrate({Obs({0.0275, 0.01, 0.01}, 4.0)});  // frame 4
  EXPECT_NEAR(t.points()[0].x(), 0.0175, 1e-15);
  t.Integrate({});  // frame 5
  EXPECT_NEAR(t.points()[0].x(), 0.0175, 1e-15);
  t.Integrate({});  // frame 6: (0.07 + 4 * 0.0275) / 8 = 0.0225
  EXPECT_NEAR(t.points()[0].x(), 0.0225, 1e-15);
  // update_every 1: every frame.
  VoxelTarget now;
  now.Integrate({Obs({0.01, 0.01, 0.01})});
  now.Integrate({Obs({0.02, 0.01, 0.01}, 3.0)});
  EXPECT_NEAR(now.points()[0].x(), 0.0175, 1e-15);
}

// The target against its definition, computed by brute force: each voxel's 20 nearest centroids
// (by squared distance, then slot), PcaNormal over them in that order, no normal above the
// crease threshold, the centroid projected onto the plane through their mean. A room corner
// (floor and two walls, centroids jittered within their voxels) integrated in two frames, the
// second moving every centroid and refreshing every plane: the grid's storage (blocks, spans
// that grow and move) and KNearest's guessed radius must give these bytes exactly.
TEST(VoxelTargetTest, PointsAndNormalsAreTheirDefinitionByBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.2, 0.8);  // within the voxel
  auto corner = [&] {
    std::vector<VoxelObservation> obs;
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j) {
        obs.push_back(Obs({kVoxel * (i + u(rng)), kVoxel * (j + u(rng)), kVoxel * u(rng)}));
        if (j < 10) {
          obs.push_back(Obs({kVoxel * (i + u(rng)), kVoxel * u(rng), kVoxel * (j + 1 + u(rng))}));
          obs.push_back(Obs({kVoxel * u(rng), kVoxel * (i + u(rng)), kVoxel * (j + 1 + u(rng))}));
        }
      }
    return obs;
  };
  VoxelTargetOptions o;
  o.crease_noise_factor = 0.0;  // the reference needs no per-voxel noise then
  VoxelTarget t(o);
  t.Integrate(corner());
  t.Integrate(corner());  // every voxel seen again: count 2 = 2 x 1, so every plane anew
  const std::vector<Eigen::Vector3d>& c = t.centroids();
  ASSERT_EQ(c.size(), 256u + 160u + 160u - 10u);  // floor, two walls sharing their corner column
  size_t creases = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    std::vector<std::pair<double, size_t>> all;
    for (size_t j = 0; j < c.size(); ++j) all.emplace_back((c[j] - c[i]).squaredNorm(), j);
    std::sort(all.begin(), all.end());
    std::vector<size_t> nb;
    for (size_t a = 0; a < 20; ++a) nb.push_back(all[a].second);
    double variation = 0.0;
    Eigen::Vector3d n = PcaNormal(c, nb, &variation, 0.0);
    if (variation > o.max_surface_variation) n.setZero(), ++creases;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t j : nb) mean += c[j];
    mean /= 20.0;
    const Eigen::Vector3d p = n.isZero() ? c[i] : Eigen::Vector3d(c[i] - n * n.dot(c[i] - mean));
    ASSERT_EQ(t.normals()[i], n) << "voxel " << i;
    ASSERT_EQ(t.points()[i], p) << "voxel " << i;
  }
  EXPECT_GT(creases, 0u);  // the corner's edges
  EXPECT_LT(creases, c.size() / 2);
}

TEST(VoxelTargetTest, BadOptionsNameTheField) {
  VoxelTargetOptions o;
  o.refresh_growth = 0.5;
  try {
    VoxelTarget t(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("refresh_growth"), std::string::npos);
  }
  o = {};
  o.search_cell = 0.0;
  EXPECT_THROW(VoxelTarget{o}, InputError);
  o = {};
  o.update_every = 0;
  try {
    VoxelTarget t(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("update_every: 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace ceilsim::localization
