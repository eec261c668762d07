// `ceilsim info --world ...`: runs the built binary (CEILSIM_BINARY).
#include <gtest/gtest.h>

#include "../common/cli_run.h"
#include <unistd.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using ceilsim::testing::CliRun;
CliRun Ceilsim(const std::string& args) { return ceilsim::testing::RunCeilsim(args); }

TEST(InfoCli, DefaultWorld) {
  const CliRun r = Ceilsim("info --world default");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("400 x 320 cells"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.025 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("10 x 8 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("75.02 m^2"), std::string::npos) << r.out;  // 120028 cells of 0.025^2
  EXPECT_NE(r.out.find("10 x 8 x 7 voxels"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warnings: none"), std::string::npos) << r.out;
}

TEST(InfoCli, MissingFileIsExitCode2) {
  const CliRun r = Ceilsim("info --world /nonexistent/world.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/world.yaml"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(InfoCli, WorldOptionIsRequired) {
  const CliRun r = Ceilsim("info");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--world"), std::string::npos) << r.err;
}

TEST(InfoCli, WarningsArePrinted) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ceilsim_info_warn";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "w.pgm", std::ios::binary) << "P5\n2 2\n255\n" << std::string(4, char(254));
  std::ofstream(dir / "w.yaml") << "image: w.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\ncolour: red\n";
  const CliRun r = Ceilsim("info --world '" + (dir / "w.yaml").string() + "'");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("unknown key 'colour' ignored"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 x 2 cells"), std::string::npos) << r.out;
}

}  // namespace
