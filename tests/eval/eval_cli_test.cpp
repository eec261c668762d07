#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "ceilsim/core/io.h"

namespace ceilsim {
namespace {

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun Ceilsim(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(CEILSIM_BINARY) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Number after `key` following the first occurrence of `section` in the JSON output.
double After(const std::string& text, const std::string& section, const std::string& key) {
  const size_t s = text.find(section);
  if (s == std::string::npos) return -1.0;
  const size_t k = text.find(key, s);
  if (k == std::string::npos) return -1.0;
  return std::stod(text.substr(k + key.size()));
}

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ceilsim_eval_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    // Truth: 31 poses along x, 0.1 m apart, 0.1 s apart. Estimate: 0.3 m to the north,
    // timestamps 5 ms later (as another SLAM system's clock might be).
    std::vector<StampedPose> truth, est;
    for (int k = 0; k <= 30; ++k) {
      StampedPose p;
      p.timestamp = 1000.0 + 0.1 * k;
      p.pose.translation() = Eigen::Vector3d(0.1 * k, 0.0, 1.0);
      truth.push_back(p);
      p.timestamp += 0.005;
      p.pose.translation().y() += 0.3;
      est.push_back(p);
    }
    truth_ = (dir_ / "truth.txt").string();
    est_ = (dir_ / "est.txt").string();
    WriteTum(truth_, truth);
    WriteTum(est_, est);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  std::string truth_, est_;
};

TEST_F(EvalCli, JsonNumbers) {
  const CliRun none = Ceilsim("eval --truth " + truth_ + " --est " + est_ + " --align none --json");
  ASSERT_EQ(none.code, 0) << none.out;
  EXPECT_NEAR(After(none.out, "\"associated\"", ": "), 31.0, 0.0);
  EXPECT_NEAR(After(none.out, "\"ate\"", "\"rmse\": "), 0.3, 1e-8);
  EXPECT_NEAR(After(none.out, "\"ate\"", "\"max\": "), 0.3, 1e-8);
  EXPECT_NEAR(After(none.out, "\"rpe\"", "\"translation_per_metre\": "), 0.0, 1e-8);
  const CliRun se3 = Ceilsim("eval --truth " + truth_ + " --est " + est_ + " --align se3 --json");
  ASSERT_EQ(se3.code, 0) << se3.out;
  EXPECT_NEAR(After(se3.out, "\"ate\"", "\"rmse\": "), 0.0, 1e-8);
}

TEST_F(EvalCli, TextOutput) {
  const CliRun r = Ceilsim("eval --truth " + truth_ + " --est " + est_ + " --align none --delta 1");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("associated poses: 31"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ATE [m]: rmse 0.300000"), std::string::npos) << r.out;
}

TEST_F(EvalCli, BadInputExitsTwo) {
  EXPECT_EQ(Ceilsim("eval --truth " + (dir_ / "missing.txt").string() + " --est " + est_).code, 2);
  EXPECT_EQ(Ceilsim("eval --truth " + truth_ + " --est " + est_ + " --align affine").code, 2);
  EXPECT_EQ(Ceilsim("eval --truth " + truth_ + " --est " + est_ + " --offset 10").code, 2);  // none associate
  EXPECT_EQ(Ceilsim("eval --truth " + truth_ + " --est " + est_ + " --delta 0").code, 2);
}

}  // namespace
}  // namespace ceilsim
