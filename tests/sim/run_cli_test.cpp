// `ceilsim run` end to end on a short scenario: files written, metrics keys present,
// same seed -> same bytes, bad input -> exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ceilsim/core/io.h"

namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  // Per process: CTest runs the tests of this file in parallel.
  const fs::path d =
      fs::temp_directory_path() / ("ceilsim_run_cli_test." + std::to_string(::getpid()));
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

const char* kScenario =
    "seed: 4\ncamera: {width: 64, height: 48}\n"
    "trajectory:\n  - {drive: 0.3}\n  - {turn: 20}\n  - {drive: 0.2}\n";

TEST(RunCliTest, WritesMapTrajectoriesMetricsAndTum) {
  std::ofstream(Dir() / "s.yaml") << kScenario;
  ASSERT_EQ(Ceilsim("run --scenario " + (Dir() / "s.yaml").string() + " --out " +
                    (Dir() / "a").string() + " --tum " + (Dir() / "tum").string()),
            0);
  for (const char* f : {"map.ply", "trajectory_true.txt", "trajectory_odom.txt",
                        "trajectory_est.txt", "metrics.json"})
    EXPECT_TRUE(fs::exists(Dir() / "a" / f)) << f;
  const std::string m = Slurp(Dir() / "a" / "metrics.json");
  for (const char* key :
       {"\"frames\": 8", "\"map.points\"", "\"map.cells\"", "\"map.bytes\"", "\"timing_ms.render\"",
        "\"timing_ms.insert\"", "\"timing_ms.target\"", "\"timing_ms.scoring\"",
        "\"map.accuracy_mean_m\"", "\"map.accuracy_max_m\"", "\"map.completeness\"",
        "\"ate.odometry_m\"", "\"ate.estimate_m\"", "\"rpe.translation_per_m\"",
        "\"landmarks.precision\"", "\"landmarks.recall\""})
    EXPECT_NE(m.find(key), std::string::npos) << key;
  // 1 + 3 + 2 + 2 frames; the TUM export has one depth image and one ground-truth line each.
  const auto truth = ceilsim::ReadTum((Dir() / "tum" / "groundtruth.txt").string());
  EXPECT_EQ(truth.size(), 8u);
  size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(Dir() / "tum" / "depth"))
    pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 8u);
  // The first true pose is the start (1.5, 2.8, 0.6) looking east: optical z = +x.
  EXPECT_NEAR(truth[0].pose.translation().x(), 1.5, 1e-9);
  EXPECT_NEAR(truth[0].pose.linear()(0, 2), 1.0, 1e-9);
}

TEST(RunCliTest, SameSeedSameBytes) {
  std::ofstream(Dir() / "s.yaml") << kScenario;
  ASSERT_EQ(Ceilsim("run --scenario " + (Dir() / "s.yaml").string() + " --out " +
                    (Dir() / "b1").string()),
            0);
  ASSERT_EQ(Ceilsim("run --scenario " + (Dir() / "s.yaml").string() + " --out " +
                    (Dir() / "b2").string()),
            0);
  EXPECT_EQ(Slurp(Dir() / "b1" / "map.ply"), Slurp(Dir() / "b2" / "map.ply"));
  EXPECT_EQ(Slurp(Dir() / "b1" / "trajectory_est.txt"), Slurp(Dir() / "b2" / "trajectory_est.txt"));
}

TEST(RunCliTest, SigtermWritesWhatIsDone) {
  // The default tour at 80 x 60 takes seconds: SIGTERM arrives in the middle of it.
  std::ofstream(Dir() / "long.yaml") << "camera: {width: 80, height: 60}\n";
  const fs::path out = Dir() / "interrupted";
  fs::remove_all(out);
  // Before fork: Dir() is named after the process.
  const std::string scenario = (Dir() / "long.yaml").string(), dir = out.string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execl(CEILSIM_BINARY, CEILSIM_BINARY, "run", "--scenario", scenario.c_str(), "--out",
            dir.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The out folder is made after the handlers are in place; then let it run a little.
  for (int i = 0; i < 600 && !fs::exists(out); ++i) ::usleep(50000);
  ::usleep(500000);
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const std::string m = Slurp(out / "metrics.json");
  EXPECT_NE(m.find("\"interrupted\": true"), std::string::npos) << m;
  const size_t at = m.find("\"frames\": ");
  ASSERT_NE(at, std::string::npos);
  const long frames = std::stol(m.substr(at + 10));
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 700) << "the run finished before the signal";
  const auto truth = ceilsim::ReadTum((out / "trajectory_true.txt").string());
  EXPECT_EQ(long(truth.size()), frames);
  EXPECT_EQ(ceilsim::ReadPly((out / "map.ply").string()).points.empty(), false);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos) << e.path();
}

TEST(RunCliTest, BadInputExitsWithTwoAndOneLine) {
  std::string err;
  EXPECT_EQ(Ceilsim("run --scenario /nonexistent.yaml", &err), 2);
  EXPECT_NE(err.find("/nonexistent.yaml"), std::string::npos);
  std::ofstream(Dir() / "bad.yaml") << "camera: {width: -3}\n";
  EXPECT_EQ(Ceilsim("run --scenario " + (Dir() / "bad.yaml").string(), &err), 2);
  EXPECT_NE(err.find("width"), std::string::npos) << err;
  EXPECT_EQ(Ceilsim("run --bogus", &err), 2);
  EXPECT_EQ(Ceilsim("frobnicate", &err), 2);
  EXPECT_EQ(Ceilsim("--help"), 0);
  EXPECT_EQ(Ceilsim("run --help"), 0);
}

}  // namespace
