// `ceilsim explore` end to end, cut short with --max-steps: files written, metrics keys,
// bad input -> exit code 2 with the value in the message.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  const fs::path d =
      fs::temp_directory_path() / ("ceilsim_explore_cli_test." + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

int Ceilsim(const std::string& args, std::string* err = nullptr) {
  const std::string errfile = (Dir() / "stderr.txt").string();
  const int rc =
      std::system((std::string(CEILSIM_BINARY) + " " + args + " >/dev/null 2>" + errfile).c_str());
  if (err) {
    std::ifstream in(errfile);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ExploreCliTest, ShortRunWritesMetricsCsvAndPlot) {
  const fs::path out = Dir() / "short";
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
      Ceilsim("explore --world /nonexistent/world.yaml --out " + (Dir() / "x").string(), &err), 2);
  EXPECT_NE(err.find("/nonexistent/world.yaml"), std::string::npos) << err;
  EXPECT_EQ(Ceilsim("explore --radius -0.2 --out " + (Dir() / "x").string(), &err), 2);
  EXPECT_NE(err.find("--radius -0.2"), std::string::npos) << err;
  EXPECT_EQ(Ceilsim("explore --max-steps -1 --out " + (Dir() / "x").string(), &err), 2);
  EXPECT_EQ(Ceilsim("explore --camera 0x0 --out " + (Dir() / "x").string(), &err), 2);
}

TEST(ExploreCliTest, SigtermWritesWhatIsDone) {
  const fs::path out = Dir() / "interrupted";
  fs::remove_all(out);
  const std::string dir = out.string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(CEILSIM_BINARY, CEILSIM_BINARY, "explore", "--camera", "64x48", "--out", dir.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The out folder is made after the handlers are in place; then let it run a little.
  for (int i = 0; i < 600 && !fs::exists(out); ++i) ::usleep(50000);
  ::usleep(1500000);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const std::string m = Slurp(out / "metrics.json");
  EXPECT_NE(m.find("\"interrupted\": true"), std::string::npos) << m;
  const size_t at = m.find("\"steps\": ");
  ASSERT_NE(at, std::string::npos) << m;
  EXPECT_LT(std::stol(m.substr(at + 9)), 6000);
  for (const char* f : {"coverage.csv", "coverage.png", "grid.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

}  // namespace
