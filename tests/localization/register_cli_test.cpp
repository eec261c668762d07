// `ceilsim register`: runs the built binary (CEILSIM_BINARY) on the shared problem.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/cli_run.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/se3.h"
#include "ceilsim/localization/transform_file.h"

namespace ceilsim::localization {
namespace {

const std::string kData = CEILSIM_SOURCE_DIR "/tests/data/icp/";

using ceilsim::testing::CliRun;
CliRun Ceilsim(const std::string& args) { return ceilsim::testing::RunCeilsim(args); }

// The 4 lines after "pose (...):" as a matrix.
Eigen::Matrix4d ParsePose(const std::string& out) {
  const size_t at = out.find("row-major):\n");
  EXPECT_NE(at, std::string::npos) << out;
  std::istringstream in(out.substr(at + 12));
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) in >> m(r, c);
  EXPECT_TRUE(bool(in)) << out;
  return m;
}

TEST(RegisterCli, SharedProblemWithinTolerance) {
  const CliRun r = Ceilsim("register --source " + kData + "icp_scan_320x240.ply --target " + kData +
                           "icp_map.ply --init " + kData + "icp_truth.txt --repeat 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Eigen::Isometry3d T_true = ReadTransformFile(kData + "icp_truth.txt", "T_true");
  Eigen::Isometry3d T;
  T.matrix() = ParsePose(r.out);
  const PoseError e = ComparePoses(T, T_true);
  EXPECT_LE(e.translation, 0.5e-3) << r.out;
  EXPECT_LE(e.rotation, Deg2Rad(0.02)) << r.out;
  EXPECT_NE(r.out.find("fitness: 1.000000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("registration: median"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("guard: accepted"), std::string::npos) << r.out;
}

TEST(RegisterCli, PointToPointAndBareSixteenNumberInit) {
  const std::string init = ::testing::TempDir() + "register_init16.txt";
  {
    const Eigen::Isometry3d T = ReadTransformFile(kData + "icp_truth.txt", "T_init");
    std::ofstream(init) << FormatTransform(T);
  }
  const CliRun r = Ceilsim("register --method point2point --threads 1 --source " + kData +
                           "icp_scan_320x240.ply --target " + kData + "icp_map.ply --init " + init);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Eigen::Isometry3d T;
  T.matrix() = ParsePose(r.out);
  const PoseError e = ComparePoses(T, ReadTransformFile(kData + "icp_truth.txt", "T_true"));
  EXPECT_LE(e.translation, 1e-2) << r.out;  // point-to-point: ~6 mm measured (docs)
  EXPECT_LE(e.rotation, Deg2Rad(0.3)) << r.out;
}

TEST(RegisterCli, BadInputExitsTwo) {
  const std::string scan = kData + "icp_scan_320x240.ply", map = kData + "icp_map.ply";
  const std::string ok = " --source " + scan + " --target " + map;
  EXPECT_EQ(Ceilsim("register --target " + map).exit_code, 2);  // --source missing
  CliRun r = Ceilsim("register --source /nonexistent/s.ply --target " + map);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/s.ply"), std::string::npos) << r.err;
  r = Ceilsim("register" + ok + " --method gicp");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gicp"), std::string::npos) << r.err;
  EXPECT_EQ(Ceilsim("register" + ok + " --threads 0").exit_code, 2);
  EXPECT_EQ(Ceilsim("register" + ok + " --repeat 0").exit_code, 2);
  EXPECT_EQ(Ceilsim("register" + ok + " --max-distance -1").exit_code, 2);
  EXPECT_EQ(Ceilsim("register" + ok + " --init " + kData + "README.md").exit_code, 2);
  EXPECT_EQ(Ceilsim("register --source " + kData + "icp_truth.txt --target " + map).exit_code, 2);
  r = Ceilsim("register" + ok + " --coarse 0.4");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("VOXEL:DISTANCE"), std::string::npos) << r.err;
  EXPECT_EQ(Ceilsim("register" + ok + " --coarse 0.4:0").exit_code, 2);
  EXPECT_EQ(Ceilsim("register" + ok + " --coarse -0.4:1").exit_code, 2);
}

// Issue 13: the shared problem started 0.25 m and 8 deg off (T_true moved along the shared
// start's own perturbation direction and turned about its axis). At the defaults the coarse
// level (0.4 m voxels, 1 m correspondences) brings it into the fine level's basin; without it
// (--coarse none, the single level of before) ICP converged 0.58 m off and the guard refused.
TEST(RegisterCli, SharedProblemConvergesFromAQuarterMetreAndEightDegrees) {
  const Eigen::Isometry3d T_true = ReadTransformFile(kData + "icp_truth.txt", "T_true");
  Eigen::Isometry3d start = T_true;
  start.linear() =
      Eigen::AngleAxisd(Deg2Rad(8.0), Eigen::Vector3d(0.188144, 0.282216, 0.940721).normalized())
          .toRotationMatrix() *
      T_true.linear();
  start.translation() += 0.25 * Eigen::Vector3d(0.830455, -0.498273, 0.249136).normalized();
  const PoseError off = ComparePoses(start, T_true);
  ASSERT_NEAR(off.translation, 0.25, 1e-12);
  ASSERT_NEAR(Rad2Deg(off.rotation), 8.0, 1e-9);
  const std::string init = ::testing::TempDir() + "register_init_025_8.txt";
  std::ofstream(init) << "T_init\n" << FormatTransform(start);
  const std::string args = "register --source " + kData + "icp_scan_320x240.ply --target " + kData +
                           "icp_map.ply --init " + init;
  CliRun r = Ceilsim(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Eigen::Isometry3d T;
  T.matrix() = ParsePose(r.out);
  const PoseError e = ComparePoses(T, T_true);
  EXPECT_LE(e.translation, 1e-3) << r.out;  // 0.19 mm measured
  EXPECT_LE(Rad2Deg(e.rotation), 0.05) << r.out;
  EXPECT_NE(r.out.find("coarse level 1: voxel 0.400 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("guard: accepted"), std::string::npos) << r.out;
  r = Ceilsim(args + " --coarse none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  T.matrix() = ParsePose(r.out);
  EXPECT_GT(ComparePoses(T, T_true).translation, 0.1) << r.out;  // 0.58 m measured
  EXPECT_NE(r.out.find("guard: refused"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace ceilsim::localization
