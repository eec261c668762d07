// ROS map_server YAML: p = (255 - gray) / 255 (gray / 255 with negate); free if
// p < free_thresh, occupied if p > occupied_thresh; unknown counts as filled.
#include <gtest/gtest.h>

#include "ceilsim/core/error.h"
#include "ceilsim/world/world_loader.h"
#include "world_files.h"

namespace ceilsim {
namespace {

using test::WorldFiles;

// A 6x3 binary PGM (P5), as map_saver writes them. Rows top first.
void WritePgm(const WorldFiles& f, const std::string& name) {
  const std::vector<std::vector<int>> rows = {
      {0, 0, 0, 0, 0, 0},
      {0, 254, 205, 100, 210, 0},  // free, unknown (p = 0.19608), unknown (p = 0.608), free (p = 0.176)
      {0, 254, 254, 254, 254, 0},
  };
  std::string pgm = "P5\n6 3\n255\n";
  for (const auto& r : rows)
    for (int v : r) pgm.push_back(char(v));
  f.Text(name, pgm);
}

const char* kRosYaml =
    "image: map.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

TEST(RosMap, OccupiedFreeUnknownAndOrigin) {
  WorldFiles f;
  WritePgm(f, "map.pgm");
  const World w = LoadWorld(f.Text("map.yaml", kRosYaml));
  EXPECT_TRUE(w.warnings.empty());
  EXPECT_EQ(w.cols, 6);
  EXPECT_EQ(w.rows, 3);
  EXPECT_DOUBLE_EQ(w.scale, 0.5);
  EXPECT_DOUBLE_EQ(w.origin.x(), -1.0);
  EXPECT_DOUBLE_EQ(w.origin.y(), 2.0);
  EXPECT_DOUBLE_EQ(w.floor, 0.0);
  EXPECT_DOUBLE_EQ(w.ceiling, 2.5);
  // Middle row is iy = 1, bottom row iy = 0.
  EXPECT_TRUE(w.IsWall(0, 1));   // black: occupied
  EXPECT_FALSE(w.IsWall(1, 1));  // 254: free
  EXPECT_TRUE(w.IsWall(2, 1));   // 205: unknown
  EXPECT_TRUE(w.IsWall(3, 1));   // 100: unknown
  EXPECT_FALSE(w.IsWall(4, 1));  // 210: free
  for (int ix = 1; ix <= 4; ++ix) EXPECT_FALSE(w.IsWall(ix, 0));
  EXPECT_DOUBLE_EQ(w.FreeArea(), 6 * 0.25);
  // The origin is the bottom-left corner: cell (1, 1) spans x in [-0.5, 0), y in [2.5, 3).
  EXPECT_FALSE(w.Occupied({-0.25, 2.75, 1.0}));
  EXPECT_TRUE(w.Occupied({0.25, 2.75, 1.0}));
  EXPECT_FALSE(w.Occupied({1.25, 2.75, 1.0}));
  EXPECT_FALSE(w.Occupied({-0.25, 2.25, 1.0}));
  EXPECT_TRUE(w.Occupied({-0.25, 1.95, 1.0}));  // below the map
  EXPECT_TRUE(w.Occupied({-1.05, 2.25, 1.0}));  // west of the map
}

TEST(RosMap, NegateFloorCeilingAndYaw) {
  WorldFiles f;
  WritePgm(f, "map.pgm");
  const World w = LoadWorld(f.Text("map.yaml",
                                   "image: map.pgm\nresolution: 1\norigin: [0, 0, 0.5]\nnegate: 1\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\nfloor: 0.1\nceiling: 2.0\n"));
  // With negate p = gray / 255: only the black pixels (p = 0) are free.
  EXPECT_FALSE(w.IsWall(0, 0));
  EXPECT_FALSE(w.IsWall(0, 2));
  EXPECT_TRUE(w.IsWall(1, 1));   // 254: p = 0.996, occupied
  EXPECT_TRUE(w.IsWall(3, 1));   // 100: p = 0.39, unknown
  EXPECT_TRUE(w.IsWall(1, 0));
  EXPECT_DOUBLE_EQ(w.FreeArea(), 6 + 2 + 2);
  EXPECT_DOUBLE_EQ(w.floor, 0.1);
  EXPECT_DOUBLE_EQ(w.ceiling, 2.0);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("yaw 0.5"), std::string::npos) << w.warnings[0];
}

TEST(RosMap, RawModeIsPercentOccupancy) {
  WorldFiles f;
  // Occupancy in percent: 0 and 10 are below free_thresh 19.6 %, 50 and 100 are not, 255 unknown.
  f.Gray("raw.png", {{0, 100, 10}, {255, 0, 50}});
  const World w = LoadWorld(f.Text("map.yaml",
                                   "image: raw.png\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: raw\n"));
  EXPECT_FALSE(w.IsWall(0, 1));
  EXPECT_TRUE(w.IsWall(1, 1));
  EXPECT_FALSE(w.IsWall(2, 1));
  EXPECT_TRUE(w.IsWall(0, 0));
  EXPECT_FALSE(w.IsWall(1, 0));
  EXPECT_TRUE(w.IsWall(2, 0));
}

TEST(RosMap, BadInputsNameFileFieldAndValue) {
  WorldFiles f;
  WritePgm(f, "map.pgm");
  auto expect = [&](const std::string& from, const std::string& to, const std::vector<std::string>& parts) {
    std::string yaml = kRosYaml;
    const size_t at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
    const std::string path = f.Text("bad.yaml", yaml);
    try {
      LoadWorld(path);
      ADD_FAILURE() << "no error for:\n" << yaml;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    }
  };
  expect("image: map.pgm", "image: other.pgm", {"image", "'other.pgm'"});
  expect("resolution: 0.5", "resolution: 0", {"resolution", "0"});
  expect("resolution: 0.5", "resolution: fine", {"resolution", "'fine'"});
  expect("resolution: 0.5\n", "", {"resolution", "missing"});
  expect("origin: [-1.0, 2.0, 0.0]", "origin: [-1.0, 2.0]", {"origin", "2 items"});
  expect("negate: 0", "negate: 2", {"negate", "'2'"});
  expect("free_thresh: 0.196", "free_thresh: 1.5", {"free_thresh", "1.5"});
  expect("occupied_thresh: 0.65", "occupied_thresh: 0.1", {"occupied_thresh", "0.1"});
  expect("free_thresh: 0.196", "free_thresh: 0.196\nmode: fancy", {"mode", "'fancy'"});
  expect("free_thresh: 0.196", "free_thresh: 0.196\nceiling: -1", {"ceiling", "-1"});
  expect("free_thresh: 0.196", "free_thresh: 0.0", {"image", "'map.pgm'", "no free"});
}

}  // namespace
}  // namespace ceilsim
