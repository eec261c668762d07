#include "ceilsim/localization/transform_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(TransformFileTest, ReadsTheTInitBlockOfTheSharedTruthFile) {
  const Eigen::Isometry3d T =
      ReadTransformFile(CEILSIM_SOURCE_DIR "/tests/data/icp/icp_truth.txt", "T_init");
  // Values copied from the file's T_init block.
  EXPECT_NEAR(T.matrix()(0, 0), -0.998095092967, 1e-9);
  EXPECT_NEAR(T.matrix()(0, 3), 4.696045479854, 1e-12);
  EXPECT_NEAR(T.matrix()(2, 1), -0.010210545572, 1e-9);
  EXPECT_NEAR(T.matrix()(1, 3), 2.625172712088, 1e-12);
  const Eigen::Isometry3d U =
      ReadTransformFile(CEILSIM_SOURCE_DIR "/tests/data/icp/icp_truth.txt", "T_true");
  EXPECT_NEAR(U.matrix()(0, 2), -0.052335956243, 1e-9);
}

TEST(TransformFileTest, ReadsSixteenBareNumbers) {
  const std::string p = Write("t16.txt", "# a shift\n1 0 0 1.5\n0,1,0,-2\n0 0 1 0.25\n0 0 0 1\n");
  const Eigen::Isometry3d T = ReadTransformFile(p);
  EXPECT_EQ(T.translation(), Eigen::Vector3d(1.5, -2, 0.25));
  EXPECT_EQ(T.linear(), Eigen::Matrix3d::Identity());
}

TEST(TransformFileTest, RejectsBadFiles) {
  EXPECT_THROW(ReadTransformFile("/nonexistent/t.txt"), InputError);
  EXPECT_THROW(ReadTransformFile(Write("t15.txt", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\n")), InputError);
  EXPECT_THROW(ReadTransformFile(Write("tword.txt", "1 0 0 0 0 1 0 zero 0 0 1 0 0 0 0 1\n")),
               InputError);
  EXPECT_THROW(ReadTransformFile(Write("trow.txt", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1\n")),
               InputError);
  EXPECT_THROW(ReadTransformFile(Write("tscale.txt", "2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n")),
               InputError);
  EXPECT_THROW(ReadTransformFile(Write("tmirror.txt", "-1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n")),
               InputError);
  try {
    ReadTransformFile(Write("tblock.txt", "T_init\n1 0 0 0\n0 1 0 0\n"));
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tblock.txt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("T_init"), std::string::npos);
  }
}

}  // namespace
}  // namespace ceilsim::localization
