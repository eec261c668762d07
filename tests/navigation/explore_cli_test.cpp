// `ceilsim explore` end to end, cut short with --max-steps: files written, metrics keys,
// bad input -> exit code 2 with the value in the message.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>

#include "../common/cli_run.h"

namespace {

namespace fs = std::filesystem;
using ceilsim::testing::Ceilsim;
using ceilsim::testing::Slurp;
using ceilsim::testing::TestDir;

TEST(ExploreCliTest, ShortRunWritesMetricsCsvAndPlot) {
  const fs::path out = TestDir() / "short";
  fs::remove_all(out);
  ASSERT_EQ(Ceilsim("explore --camera 64x48 --max-steps 12 --out " + out.string()), 0);
  const std::string m = Slurp(out / "metrics.json");
  for (const char* key : {"\"coverage\"", "\"bumps\": 0", "\"path_length_m\"", "\"steps\": 12",
                          "\"time\"", "\"stop_reason\": \"max_steps\""})
    EXPECT_NE(m.find(key), std::string::npos) << key << " in " << m;
  const std::string csv = Slurp(out / "coverage.csv");
  EXPECT_EQ(csv.rfind("step,path_length_m,coverage,time_s,position_error_m,yaw_error_deg\n0,", 0),
            0u)
      << csv;
  EXPECT_NE(csv.find("\n12,"), std::string::npos) << csv;
  const std::string png = Slurp(out / "coverage.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_TRUE(fs::exists(out / "grid.png"));
  EXPECT_TRUE(fs::exists(out / "coverage_miss.png"));
}

TEST(ExploreCliTest, BadInputExitsWithCodeTwo) {
  std::string err;
  EXPECT_EQ(
      Ceilsim("explore --world /nonexistent/world.yaml --out " + (TestDir() / "x").string(), &err),
      2);
  EXPECT_NE(err.find("/nonexistent/world.yaml"), std::string::npos) << err;
  EXPECT_EQ(Ceilsim("explore --radius -0.2 --out " + (TestDir() / "x").string(), &err), 2);
  EXPECT_NE(err.find("--radius -0.2"), std::string::npos) << err;
  EXPECT_EQ(Ceilsim("explore --max-steps -1 --out " + (TestDir() / "x").string(), &err), 2);
  EXPECT_EQ(Ceilsim("explore --camera 0x0 --out " + (TestDir() / "x").string(), &err), 2);
}

TEST(ExploreCliTest, SigtermWritesWhatIsDone) {
  const fs::path out = TestDir() / "interrupted", log = TestDir() / "progress.txt";
  fs::remove_all(out);
  fs::remove(log);
  const pid_t pid = ceilsim::testing::StartCeilsim(
      {"explore", "--camera", "64x48", "--progress", "--out", out.string()}, "/dev/null",
      log.string());
  ASSERT_GT(pid, 0);
  // The signal goes after two progress lines (--progress: a line at every 50th step, from
  // step 0): the handlers are in place and at least 50 steps are done, however loaded the
  // machine.
  const auto lines = [&] {
    const std::string text = Slurp(log.string());
    int n = text.rfind("step ", 0) == 0;
    for (size_t at = text.find("\nstep "); at != std::string::npos;
         at = text.find("\nstep ", at + 1))
      ++n;
    return n;
  };
  const bool started =
      ceilsim::testing::WaitUntil([&] { return lines() >= 2; }, std::chrono::minutes(2));
  const int status = ceilsim::testing::SignalAndWait(pid, SIGTERM);
  ASSERT_TRUE(started) << "not two progress lines in 2 minutes: " << Slurp(log.string());
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << Slurp(log.string());
  const std::string m = Slurp(out / "metrics.json");
  EXPECT_NE(m.find("\"interrupted\": true"), std::string::npos) << m;
  const size_t at = m.find("\"steps\": ");
  ASSERT_NE(at, std::string::npos) << m;
  const long steps = std::stol(m.substr(at + 9));
  EXPECT_GE(steps, 50);
  EXPECT_LT(steps, 6000);
  for (const char* f : {"coverage.csv", "coverage.png", "grid.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

}  // namespace
