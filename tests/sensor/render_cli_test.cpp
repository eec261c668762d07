// The render verb end to end: a box world written as a PGM + YAML, rendered to PFM and read
// back; bad input exits 2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ceilsim/core/io.h"

namespace ceilsim {
namespace {

namespace fs = std::filesystem;

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ceilsim_render_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // 200 x 200 pixels at 0.025 m, a white (wall) border ring: free x, y in [0.025, 4.975).
    std::ofstream pgm(dir_ / "box.pgm", std::ios::binary);
    pgm << "P5\n200 200\n255\n";
    for (int j = 0; j < 200; ++j)
      for (int i = 0; i < 200; ++i) pgm.put(char(i == 0 || j == 0 || i == 199 || j == 199 ? 255 : 0));
    pgm.close();
    std::ofstream(dir_ / "box.yaml") << "walls: box.pgm\nscale: 0.025\nfloor: 0.0\nceiling: 2.5\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  int Run(const std::string& args) {
    const std::string cmd = std::string(CEILSIM_BINARY) + " render " + args + " > " + (dir_ / "log").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string World() const { return (dir_ / "box.yaml").string(); }
  fs::path dir_;
};

TEST_F(RenderCli, WritesPfmWithKnownCentreRange) {
  const std::string out = (dir_ / "r.pfm").string();
  ASSERT_EQ(Run("--world " + World() + " --pose 2.5,2.5,1,0,0,0 --size 321x241 --threads 2 --out " + out), 0);
  const ImageF im = ReadPfm(out);
  ASSERT_EQ(im.width, 321);
  ASSERT_EQ(im.height, 241);
  EXPECT_NEAR(im.at(160, 120), 2.475, 1e-5);  // east wall face x = 4.975
  // DEPTH of the wall rows is the wall's distance everywhere.
  const std::string dout = (dir_ / "d.pfm").string();
  ASSERT_EQ(Run("--world " + World() + " --pose 2.5,2.5,1,0,0,0 --size 321x241 --depth --out " + dout), 0);
  EXPECT_NEAR(ReadPfm(dout).at(0, 120), 2.475, 1e-5);
}

TEST_F(RenderCli, PosesFileAndPng16) {
  std::ofstream(dir_ / "poses.txt") << "# two frames\n2.5,2.5,1,0,0,0\n\n2.5,2.5,1,90,0,0  # north\n";
  const std::string out = (dir_ / "f{i}.png").string();
  ASSERT_EQ(Run("--world " + World() + " --poses " + (dir_ / "poses.txt").string() +
                " --size 321x241 --method march --time --out " + out), 0);
  EXPECT_NEAR(ReadPng16((dir_ / "f00.png").string()).at(160, 120), 2.48, 0.0101);
  EXPECT_NEAR(ReadPng16((dir_ / "f01.png").string()).at(160, 120), 2.48, 0.0101);
}

TEST_F(RenderCli, BadInputExitsTwo) {
  const std::string ok = "--world " + World() + " --pose 2.5,2.5,1,0,0,0 ";
  const std::string out = " --out " + (dir_ / "x.pfm").string();
  EXPECT_EQ(Run(ok + "--size 0x10" + out), 2);
  EXPECT_EQ(Run(ok + "--method fast" + out), 2);
  EXPECT_EQ(Run(ok + "--noise loud" + out), 2);
  EXPECT_EQ(Run(ok + "--hfov 200" + out), 2);
  EXPECT_EQ(Run(ok + "--step -1 --method march" + out), 2);
  EXPECT_EQ(Run(ok + "--out " + (dir_ / "x.jpg").string()), 2);
  EXPECT_EQ(Run(ok), 2);  // no --out
  EXPECT_EQ(Run("--world " + World() + " --pose 1,2" + out), 2);
  EXPECT_EQ(Run("--world " + (dir_ / "missing.yaml").string() + " --pose 2.5,2.5,1,0,0,0" + out), 2);
  EXPECT_EQ(Run("--world " + World() + " --poses " + (dir_ / "none.txt").string() + out), 2);
  EXPECT_EQ(Run("--world " + World() + " --pose 2.5,2.5,1,0,0,0 --bogus" + out), 2);
}

}  // namespace
}  // namespace ceilsim
