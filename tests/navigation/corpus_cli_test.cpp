// `ceilsim run --world` (a planned tour) on a hand-made ROS map, and `explore` /
// `relocalize-bench --world` on a building of the corpus (short runs: they work, not how well).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/cli_run.h"

namespace {

namespace fs = std::filesystem;
using ceilsim::testing::Ceilsim;
using ceilsim::testing::Slurp;
using ceilsim::testing::TestDir;

// A small camera and no noise: these tests check the verbs work, quickly.
fs::path SmallScenario(const std::string& name) {
  const fs::path p = TestDir() / (name + ".yaml");
  std::ofstream(p) << "camera:\n  width: 32\n  height: 24\nnoise: none\nodometry: none\n"
                   << "localization:\n  mode: odometry\n";
  return p;
}

// Two rooms of 3 x 3 m as a ROS map (0.05 m, 254 free, 0 occupied), a 1 m door, origin (0, 0).
fs::path TwoRoomMap() {
  const int cols = 122, rows = 62;
  std::string px(size_t(cols) * rows, char(254));
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const int iy = rows - 1 - j;  // row 0 of the image is the top
      const bool wall = i == 0 || iy == 0 || i == cols - 1 || iy == rows - 1 ||
                        (i == 60 && !(iy >= 20 && iy < 40));
      if (wall) px[size_t(j) * cols + i] = 0;
    }
  std::ofstream(TestDir() / "rooms.pgm", std::ios::binary) << "P5\n"
                                                           << cols << " " << rows << "\n255\n"
                                                           << px;
  const fs::path y = TestDir() / "rooms.yaml";
  std::ofstream(y) << "image: rooms.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                   << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return y;
}

TEST(CorpusCliTest, RunWorldDrivesAPlannedTourThroughBothRoomsAndBack) {
  const fs::path out = TestDir() / "run";
  std::string log;
  ASSERT_EQ(Ceilsim("run --world " + TwoRoomMap().string() + " --scenario " +
                        SmallScenario("small").string() + " --out " + out.string(),
                    nullptr, &log),
            0)
      << log;
  EXPECT_NE(log.find("tour            planned on the true map: 2 waypoints"), std::string::npos)
      << log;
  const std::string m = Slurp(out / "metrics.json");
  EXPECT_NE(m.find("\"tour.planned\": true"), std::string::npos) << m;
  EXPECT_NE(m.find("\"tour.waypoints\": 2"), std::string::npos) << m;
  // The true trajectory ends where it began (the freest place of room A or B) and reaches both
  // rooms: x < 3 and x > 3.05 both occur.
  std::ifstream t(out / "trajectory_true.txt");
  std::string line;
  double first_x = 0, first_y = 0, x = 0, y = 0, min_x = 1e9, max_x = -1e9;
  int n = 0;
  while (std::getline(t, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    double ts;
    in >> ts >> x >> y;
    if (n++ == 0) first_x = x, first_y = y;
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
  }
  ASSERT_GT(n, 10);
  EXPECT_NEAR(x, first_x, 1e-4);
  EXPECT_NEAR(y, first_y, 1e-4);
  EXPECT_LT(min_x, 2.5);
  EXPECT_GT(max_x, 3.6);
  // A start in the wall is a clear error (exit 2) naming the pose.
  std::ofstream(TestDir() / "inwall.yaml") << "world: " << TwoRoomMap().string()
                                           << "\nrobot:\n  start: [3.02, 0.5, 0]\ntrajectory: []\n";
  EXPECT_EQ(Ceilsim("run --scenario " + (TestDir() / "inwall.yaml").string() + " --out " +
                        (TestDir() / "bad").string(),
                    nullptr, &log),
            2);
}

TEST(CorpusCliTest, ExploreAndRelocalizeBenchRunOnACorpusBuilding) {
  const std::string house = std::string(CEILSIM_SOURCE_DIR) + "/assets/corpus/house.yaml";
  std::string log;
  const fs::path ex = TestDir() / "explore";
  ASSERT_EQ(
      Ceilsim("explore --world " + house + " --camera 32x24 --max-steps 40 --out " + ex.string(),
              nullptr, &log),
      0)
      << log;
  const std::string m = Slurp(ex / "metrics.json");
  for (const char* key : {"\"stop_reason\": \"max_steps\"", "\"grid_cells\"", "\"frontiers_left\"",
                          "\"goals_abandoned\""})
    EXPECT_NE(m.find(key), std::string::npos) << key << " in " << m;
  const fs::path rb = TestDir() / "reloc";
  ASSERT_EQ(Ceilsim("relocalize-bench --world " + house + " --scenario " +
                        SmallScenario("reloc").string() + " --trials 2 --out " + rb.string(),
                    nullptr, &log),
            0)
      << log;
  EXPECT_NE(Slurp(rb / "metrics.json").find("\"trials\": 2"), std::string::npos);
}

}  // namespace
