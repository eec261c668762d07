// The building corpus (docs/world.md "The building corpus"): every building loads as a ROS
// map_server world, has the size, and its rooms and corridors are reachable floor.
#include "buildings.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "ceilsim/explore/coverage.h"
#include "ceilsim/explore/exploration_run.h"
#include "ceilsim/explore/tour_planner.h"
#include "ceilsim/world/world_loader.h"

namespace ceilsim {
namespace {

namespace bld = buildings;
namespace fs = std::filesystem;

constexpr double kRadius = 0.2;  // the default scenario's robot

struct Loaded {
  bld::Building plan;
  World world;
};

Loaded Load(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ceilsim_buildings_" + std::to_string(::getpid()) + "_" + name);
  Loaded l{bld::Make(name, bld::DefaultSeed(name)), {}};
  EXPECT_TRUE(bld::Write(l.plan, dir.string()));
  l.world = LoadWorld((dir / (name + ".yaml")).string());
  fs::remove_all(dir);
  return l;
}

// A reachable world cell inside the rectangle, i.e. the disc can get into it.
bool Reaches(const CoverageScorer& s, const World& w, const std::array<double, 4>& r) {
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const Eigen::Vector2d c = w.CellMin(ix, iy) + Eigen::Vector2d::Constant(w.scale / 2);
      if (c.x() > r[0] && c.x() < r[2] && c.y() > r[1] && c.y() < r[3] &&
          s.reachable()[size_t(iy) * w.cols + ix])
        return true;
    }
  return false;
}

// Loads, checks the size against the minimum and every room / corridor reachable from
// the explorer's start; returns the reachable floor in m^2.
double Check(const std::string& name, double min_w, double min_h, double res) {
  const Loaded l = Load(name);
  const World& w = l.world;
  EXPECT_TRUE(w.warnings.empty()) << name << ": " << (w.warnings.empty() ? "" : w.warnings[0]);
  EXPECT_DOUBLE_EQ(w.scale, res) << name;
  const auto& o = l.plan.outline;
  EXPECT_GE(o[2] - o[0], min_w) << name;
  EXPECT_GE(o[3] - o[1], min_h) << name;
  // The image is the building and a 1 m unknown margin around it; origin at (-1, -1).
  EXPECT_NEAR(w.Extent().x(), o[2] - o[0] + 2.0, res) << name;
  EXPECT_NEAR(w.Extent().y(), o[3] - o[1] + 2.0, res) << name;
  EXPECT_NEAR(w.origin.x(), -1.0, 1e-12) << name;
  // Outside the outer wall everything is filled (unknown in the map).
  EXPECT_TRUE(w.Occupied({-0.5, -0.5, 1.0})) << name;
  EXPECT_TRUE(w.Occupied({o[2] + 0.5, o[3] + 0.5, 1.0})) << name;
  const PlanarPose start = ChooseExploreStart(w, kRadius);
  const CoverageScorer s(w, start, kRadius);
  for (const auto& r : l.plan.rooms)
    EXPECT_TRUE(Reaches(s, w, r)) << name << ": room " << r[0] << "," << r[1];
  for (const auto& r : l.plan.corridors)
    EXPECT_TRUE(Reaches(s, w, r)) << name << ": corridor " << r[0] << "," << r[1];
  // The reachable floor lies inside the building and is most of its free floor: the rest is
  // the one-cell strip a disc cannot reach in the ragged corners, and what lies behind the
  // one-cell gaps (nothing: gaps join two reachable rooms). Furniture stands on free map cells.
  size_t free_cells = 0;
  for (uint8_t v : w.wall) free_cells += v == 0;
  double free_m2 = double(free_cells) * res * res;
  for (const bld::Box& f : l.plan.furniture) free_m2 -= (f.x1 - f.x0) * (f.y1 - f.y0);  // not floor
  EXPECT_LE(s.reachable_area(), free_m2 + 1e-9) << name;
  EXPECT_GE(s.reachable_area(), 0.85 * free_m2) << name;
  EXPECT_LE(s.reachable_area(), (o[2] - o[0]) * (o[3] - o[1])) << name;
  return s.reachable_area();
}

TEST(Buildings, Warehouse) {
  const double a = Check("warehouse", 30.0, 50.0, 0.05);
  // 32 x 52 m less walls, six rack rows of 2.2 m x ~35 m and pallets: 1,000-1,300 m^2.
  EXPECT_GT(a, 1000.0);
  EXPECT_LT(a, 1300.0);
  EXPECT_GE(Load("warehouse").plan.corridors.size(), 6u);  // the aisles and the cross aisle
}

TEST(Buildings, Office) {
  const double a = Check("office", 40.0, 20.0, 0.04);
  EXPECT_GT(a, 600.0);
  EXPECT_LT(a, 44.0 * 22.0);
  EXPECT_GE(Load("office").plan.rooms.size(), 20u);
}

TEST(Buildings, Corridor) {
  Check("corridor", 60.0, 10.0, 0.05);
  const Loaded l = Load("corridor");
  ASSERT_EQ(l.plan.corridors.size(), 1u);
  const auto& c = l.plan.corridors[0];
  EXPECT_GE(c[2] - c[0], 60.0);
  // The corridor's two ends are joined by free cells along its middle (a straight 68 m run).
  const double y = (c[1] + c[3]) / 2;
  int blocked = 0;
  for (double x = c[0] + 0.3; x < c[2] - 0.3; x += 0.05) blocked += l.world.Occupied({x, y, 1.0});
  EXPECT_LE(blocked, 3);  // speckle at most: single cells
}

TEST(Buildings, OpenHall) {
  const double a = Check("open_hall", 30.0, 30.0, 0.05);
  EXPECT_GT(a, 30.0 * 30.0);
  // From the middle every outer wall is beyond the camera's 8 m range.
  const Loaded l = Load("open_hall");
  const auto& o = l.plan.outline;
  const double mx = (o[0] + o[2]) / 2, my = (o[1] + o[3]) / 2;
  EXPECT_GT(std::min({mx - o[0], o[2] - mx, my - o[1], o[3] - my}) - 1.0, 8.0);
}

TEST(Buildings, House) {
  const double a = Check("house", 12.0, 10.0, 0.03);
  EXPECT_GT(a, 80.0);
  const Loaded l = Load("house");
  ASSERT_EQ(l.world.objects.size(), l.plan.furniture.size());
  EXPECT_GE(l.world.objects.size(), 8u);
  for (size_t i = 0; i < l.world.objects.size(); ++i) {
    const VoxelObject& o = l.world.objects[i];
    const bld::Box& f = l.plan.furniture[i];
    EXPECT_NEAR(o.position.x(), f.x0, 1e-9);
    EXPECT_NEAR(o.Max().x(), f.x1, 1e-9) << f.what;
    EXPECT_NEAR(o.Max().z(), f.height, 1e-9) << f.what;
    // Low: the camera (0.6 m) sees over most of it; on the floor; within the robot's band.
    EXPECT_LE(f.height, 0.9) << f.what;
    EXPECT_GE(f.height, 0.4) << f.what;
    EXPECT_DOUBLE_EQ(o.position.z(), 0.0);
    // The floor under it is free in the map (a laser above it would not see it).
    const Eigen::Vector2i c = l.world.CellOf((f.x0 + f.x1) / 2, (f.y0 + f.y1) / 2);
    EXPECT_FALSE(l.world.IsWall(c.x(), c.y())) << f.what;
  }
}

TEST(Buildings, LookLikeSlamMaps) {
  // Unknown, free and occupied all present; ragged faces (a wall face that is not straight)
  // and at least one one-cell gap through an interior wall in the walled buildings.
  for (const std::string& n : bld::Names()) {
    const bld::Building b = bld::Make(n, bld::DefaultSeed(n));
    std::map<int, size_t> hist;
    for (uint8_t c : b.cells) ++hist[c];
    EXPECT_GT(hist[bld::kUnknown], 0u) << n;
    EXPECT_GT(hist[bld::kFree], hist[bld::kOccupied]) << n;
    if (n != "open_hall") {
      EXPECT_GE(b.through_gaps, 1) << n;
    }
  }
}

TEST(Buildings, PlannedTourVisitsEveryRoomAndCorridor) {
  // `ceilsim run --world`'s tour (tour_planner.h) on every building: the robot's path passes
  // through every room and corridor of the plan (sampled every 0.1 m), and ends at the start.
  for (const std::string& n : bld::Names()) {
    const Loaded l = Load(n);
    const PlanarPose start = ChooseExploreStart(l.world, kRadius);
    const PlannedTour t = PlanTour(l.world, start, kRadius);
    std::vector<PlanarPose> along{start};
    PlanarPose p = start;
    for (const Motion& m : t.motions) {
      if (m.kind != Motion::Kind::kDrive) {
        p = Compose(p, 0.0, m.value);
        continue;
      }
      for (double d = 0.1; d < m.value; d += 0.1) along.push_back(Compose(p, d, 0.0));
      p = Compose(p, m.value, 0.0);
      along.push_back(p);
    }
    auto passes = [&](const std::array<double, 4>& r) {
      for (const PlanarPose& q : along)
        if (q.x > r[0] && q.x < r[2] && q.y > r[1] && q.y < r[3]) return true;
      return false;
    };
    for (const auto& r : l.plan.rooms)
      EXPECT_TRUE(passes(r)) << n << ": room " << r[0] << "," << r[1];
    for (const auto& r : l.plan.corridors)
      EXPECT_TRUE(passes(r)) << n << ": corridor " << r[0] << "," << r[1];
    // At least one waypoint a room (the large ones have several), and the motions bring the
    // robot back.
    EXPECT_GE(t.waypoints.size(), l.plan.rooms.size()) << n;
    std::printf("%s: %zu waypoints, %.1f m, %.0f deg, %.1f of %.1f m^2 reachable\n", n.c_str(),
                t.waypoints.size(), t.length_m, Rad2Deg(t.turned_rad), t.reachable_m2, t.free_m2);
    EXPECT_NEAR(p.x, start.x, 1e-6) << n;
    EXPECT_NEAR(p.y, start.y, 1e-6) << n;
    EXPECT_GT(t.reachable_m2, 0.5 * t.free_m2) << n;
  }
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(Buildings, CommittedFilesAreTheGeneratorsOutput) {
  // assets/corpus/ is what build/bin/buildings writes, byte for byte (regenerate after a
  // change).
  const fs::path dir =
      fs::temp_directory_path() / ("ceilsim_buildings_" + std::to_string(::getpid()) + "_all");
  const fs::path committed = fs::path(CEILSIM_SOURCE_DIR) / "assets" / "corpus";
  for (const std::string& n : bld::Names()) {
    ASSERT_TRUE(bld::Write(bld::Make(n, bld::DefaultSeed(n)), dir.string()));
    for (const char* ext : {".yaml", ".pgm"}) {
      const std::string a = Slurp(dir / (n + ext)), b = Slurp(committed / (n + ext));
      EXPECT_FALSE(a.empty()) << n << ext;
      EXPECT_TRUE(a == b) << n << ext << " differs from " << (committed / (n + ext)).string();
    }
  }
  for (const auto& e : fs::directory_iterator(dir / "house_furniture"))
    EXPECT_EQ(Slurp(e.path()), Slurp(committed / "house_furniture" / e.path().filename()))
        << e.path();
  fs::remove_all(dir);
}

TEST(Buildings, Deterministic) {
  for (const std::string& n : bld::Names())
    EXPECT_EQ(bld::Make(n, 7).cells, bld::Make(n, 7).cells) << n;
  EXPECT_NE(bld::Make("office", 7).cells, bld::Make("office", 8).cells);
  EXPECT_THROW(bld::Make("castle", 1), std::invalid_argument);
}

}  // namespace
}  // namespace ceilsim
