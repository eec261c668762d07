// `ceilsim run` end to end on a short scenario: files written, metrics keys present,
// same seed -> same bytes, bad input -> exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/cli_run.h"
#include "ceilsim/core/io.h"

namespace {

namespace fs = std::filesystem;
using ceilsim::testing::Ceilsim;
using ceilsim::testing::Slurp;
using ceilsim::testing::TestDir;

const char* kScenario =
    "seed: 4\ncamera: {width: 64, height: 48}\n"
    "trajectory:\n  - {drive: 0.3}\n  - {turn: 20}\n  - {drive: 0.2}\n";

TEST(RunCliTest, WritesMapTrajectoriesMetricsAndTum) {
  std::ofstream(TestDir() / "s.yaml") << kScenario;
  ASSERT_EQ(Ceilsim("run --scenario " + (TestDir() / "s.yaml").string() + " --out " +
                    (TestDir() / "a").string() + " --tum " + (TestDir() / "tum").string()),
            0);
  for (const char* f : {"map.ply", "trajectory_true.txt", "trajectory_odom.txt",
                        "trajectory_est.txt", "metrics.json"})
    EXPECT_TRUE(fs::exists(TestDir() / "a" / f)) << f;
  const std::string m = Slurp(TestDir() / "a" / "metrics.json");
  for (const char* key :
       {"\"frames\": 8", "\"map.points\"", "\"map.cells\"", "\"map.bytes\"", "\"timing_ms.render\"",
        "\"timing_ms.insert\"", "\"timing_ms.target\"", "\"timing_ms.scoring\"",
        "\"map.accuracy_mean_m\"", "\"map.accuracy_max_m\"", "\"map.completeness\"",
        "\"ate.odometry_m\"", "\"ate.estimate_m\"", "\"rpe.translation_per_m\"",
        "\"landmarks.precision\"", "\"landmarks.recall\""})
    EXPECT_NE(m.find(key), std::string::npos) << key;
  // 1 + 3 + 2 + 2 frames; the TUM export has one depth image and one ground-truth line each.
  const auto truth = ceilsim::ReadTum((TestDir() / "tum" / "groundtruth.txt").string());
  EXPECT_EQ(truth.size(), 8u);
  size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(TestDir() / "tum" / "depth"))
    pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 8u);
  // The first true pose is the start (1.5, 2.8, 0.6) looking east: optical z = +x.
  EXPECT_NEAR(truth[0].pose.translation().x(), 1.5, 1e-9);
  EXPECT_NEAR(truth[0].pose.linear()(0, 2), 1.0, 1e-9);
}

TEST(RunCliTest, SameSeedSameBytes) {
  std::ofstream(TestDir() / "s.yaml") << kScenario;
  ASSERT_EQ(Ceilsim("run --scenario " + (TestDir() / "s.yaml").string() + " --out " +
                    (TestDir() / "b1").string()),
            0);
  ASSERT_EQ(Ceilsim("run --scenario " + (TestDir() / "s.yaml").string() + " --out " +
                    (TestDir() / "b2").string()),
            0);
  EXPECT_EQ(Slurp(TestDir() / "b1" / "map.ply"), Slurp(TestDir() / "b2" / "map.ply"));
  EXPECT_EQ(Slurp(TestDir() / "b1" / "trajectory_est.txt"),
            Slurp(TestDir() / "b2" / "trajectory_est.txt"));
}

TEST(RunCliTest, SigtermWritesWhatIsDone) {
  // The default tour at 80 x 60 (718 frames) takes seconds: SIGTERM arrives in the middle of it.
  std::ofstream(TestDir() / "long.yaml") << "camera: {width: 80, height: 60}\n";
  const fs::path out = TestDir() / "interrupted", log = TestDir() / "progress.txt";
  fs::remove_all(out);
  fs::remove(log);
  const pid_t pid = ceilsim::testing::StartCeilsim(
      {"run", "--scenario", (TestDir() / "long.yaml").string(), "--out", out.string()}, "/dev/null",
      log.string());
  ASSERT_GT(pid, 0);
  // The signal goes once the run has printed its first progress line (stderr is no terminal: a
  // line at each tenth, so a tenth of the tour is done): its handlers are in place and the
  // fused map holds confirmed surfels (a surfel needs 2 frames). A fixed pause after the out
  // folder appeared could end on a loaded machine before the second frame: an empty map.ply.
  const bool started = ceilsim::testing::WaitUntil(
      [&] { return Slurp(log.string()).find(" frames ") != std::string::npos; },
      std::chrono::minutes(2));
  const int status = ceilsim::testing::SignalAndWait(pid, SIGTERM);
  ASSERT_TRUE(started) << "no progress line in 2 minutes: " << Slurp(log.string());
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM) << Slurp(log.string());
  const std::string m = Slurp(out / "metrics.json");
  EXPECT_NE(m.find("\"interrupted\": true"), std::string::npos) << m;
  const size_t at = m.find("\"frames\": ");
  ASSERT_NE(at, std::string::npos);
  const long frames = std::stol(m.substr(at + 10));
  EXPECT_GE(frames, 71);
  EXPECT_LT(frames, 718) << "the run finished before the signal";
  const auto truth = ceilsim::ReadTum((out / "trajectory_true.txt").string());
  EXPECT_EQ(long(truth.size()), frames);
  EXPECT_EQ(ceilsim::ReadPly((out / "map.ply").string()).points.empty(), false);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos) << e.path();
}

// metrics.json without its timing lines (wall_time_s, timing_ms.*): what the run computed.
std::string Scores(const fs::path& metrics) {
  std::istringstream in(Slurp(metrics));
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("\"timing_ms.") == std::string::npos &&
        line.find("\"wall_time_s\"") == std::string::npos)
      out += line + "\n";
  return out;
}

TEST(RunCliTest, ScoringBesideTheStepGivesTheBytesOfScoringAfterIt) {
  std::ofstream(TestDir() / "s.yaml") << kScenario;
  const std::string run = "run --scenario " + (TestDir() / "s.yaml").string() + " --out ";
  ASSERT_EQ(Ceilsim(run + (TestDir() / "after").string() + " --scoring after"), 0);
  ASSERT_EQ(Ceilsim(run + (TestDir() / "beside").string()), 0);  // the default
  ASSERT_EQ(Ceilsim(run + (TestDir() / "niced").string() + " --scoring-nice 10"), 0);
  for (const char* f :
       {"map.ply", "trajectory_true.txt", "trajectory_odom.txt", "trajectory_est.txt"})
    EXPECT_EQ(Slurp(TestDir() / "after" / f), Slurp(TestDir() / "beside" / f)) << f;
  const std::string after = Scores(TestDir() / "after" / "metrics.json");
  EXPECT_EQ(after, Scores(TestDir() / "beside" / "metrics.json"));
  EXPECT_EQ(after, Scores(TestDir() / "niced" / "metrics.json"));
  EXPECT_EQ(Slurp(TestDir() / "after" / "map.ply"), Slurp(TestDir() / "niced" / "map.ply"));
  // The scores are there to compare: two landmark-scored frames (0 and 5), a completeness.
  EXPECT_NE(after.find("\"landmarks.scored_frames\": 2"), std::string::npos) << after;
  EXPECT_NE(after.find("\"map.completeness\""), std::string::npos);
  std::string err;
  EXPECT_EQ(Ceilsim(run + (TestDir() / "bad").string() + " --scoring sideways", &err), 2);
  EXPECT_NE(err.find("--scoring 'sideways'"), std::string::npos) << err;
  EXPECT_EQ(Ceilsim(run + (TestDir() / "bad").string() + " --scoring-nice 20", &err), 2);
  EXPECT_NE(err.find("--scoring-nice 20"), std::string::npos) << err;
}

TEST(RunCliTest, BadInputExitsWithTwoAndOneLine) {
  std::string err;
  EXPECT_EQ(Ceilsim("run --scenario /nonexistent.yaml", &err), 2);
  EXPECT_NE(err.find("/nonexistent.yaml"), std::string::npos);
  std::ofstream(TestDir() / "bad.yaml") << "camera: {width: -3}\n";
  EXPECT_EQ(Ceilsim("run --scenario " + (TestDir() / "bad.yaml").string(), &err), 2);
  EXPECT_NE(err.find("width"), std::string::npos) << err;
  EXPECT_EQ(Ceilsim("run --bogus", &err), 2);
  EXPECT_EQ(Ceilsim("frobnicate", &err), 2);
  EXPECT_EQ(Ceilsim("--help"), 0);
  EXPECT_EQ(Ceilsim("run --help"), 0);
}

}  // namespace
