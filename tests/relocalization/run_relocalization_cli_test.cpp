// `ceilsim run --kidnap / --lost / --no-relocalize`: a kidnap from the command line the robot is
// told about gives one lost episode in metrics.json; bad values exit with 2 naming the option.
// `ceilsim relocalize-bench`: bad values exit with 2 before the (long) mapping.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "../common/cli_run.h"

namespace {

namespace fs = std::filesystem;
using ceilsim::testing::Ceilsim;
using ceilsim::testing::Slurp;
using ceilsim::testing::TestDir;

// Three motions at 64 x 48 in the default world (start 1.5, 2.8), split into 7 script steps
// (0.1 m, 10 deg each).
const char* kScenario =
    "seed: 4\ncamera: {width: 64, height: 48}\n"
    "trajectory:\n  - {drive: 0.3}\n  - {turn: 20}\n  - {drive: 0.2}\n";

std::string Scenario() {
  const fs::path p = TestDir() / "s.yaml";
  std::ofstream(p) << kScenario;
  return p.string();
}

TEST(RunRelocalizationCliTest, ToldLostFromTheCommandLine) {
  // Kidnapped after step 1 (0.3 m away, the robot not told), told lost after step 2: one
  // episode, with recovery frames (turns in place) after step 3's frame.
  ASSERT_EQ(Ceilsim("run --scenario " + Scenario() + " --out " + (TestDir() / "a").string() +
                    " --kidnap 1:1.8,3.0,10 --lost 2"),
            0);
  const std::string m = Slurp(TestDir() / "a" / "metrics.json");
  EXPECT_NE(m.find("\"relocalization.enabled\": true"), std::string::npos) << m;
  EXPECT_NE(m.find("\"relocalization.lost_events\": 1"), std::string::npos) << m;
  EXPECT_NE(m.find("\"relocalization.recovery_frames\""), std::string::npos);
  EXPECT_NE(m.find("\"relocalization.state\""), std::string::npos);
  // Off: the same kidnap, no episode, 1 + 7 frames.
  ASSERT_EQ(Ceilsim("run --scenario " + Scenario() + " --out " + (TestDir() / "b").string() +
                    " --kidnap 1:1.8,3.0,10 --lost 2 --no-relocalize"),
            0);
  const std::string off = Slurp(TestDir() / "b" / "metrics.json");
  EXPECT_NE(off.find("\"relocalization.lost_events\": 0"), std::string::npos) << off;
  EXPECT_NE(off.find("\"frames\": 8"), std::string::npos) << off;
}

TEST(RunRelocalizationCliTest, BadValuesExitWith2NamingTheOption) {
  const std::string base = "run --scenario " + Scenario() + " --out " + (TestDir() / "c").string();
  struct Case {
    const char* args;
    const char* message;
  };
  for (const Case& c : {
           Case{" --kidnap 1.8,3.0,10", "--kidnap '1.8,3.0,10': expected STEP:X,Y,YAW_DEG"},
           Case{" --kidnap x:1,2,3", "--kidnap 'x:1,2,3': step 'x' is not an integer >= 0"},
           Case{" --kidnap -1:1,2,3", "step '-1' is not an integer >= 0"},
           Case{" --kidnap 1:1,2", "'1,2' is not three numbers X,Y,YAW_DEG"},
           Case{" --kidnap 1:1,2,zz", "'1,2,zz' is not three numbers X,Y,YAW_DEG"},
           Case{" --kidnap 9:1.8,3.0,0", "--kidnap: step 9 is not before the script's last"},
           Case{" --lost 7", "--lost: step 7 is not before the script's last (7 steps)"},
           Case{" --lost two", "--lost 'two': step 'two' is not an integer >= 0"},
           Case{" --kidnap 1:-50,3,0", "--kidnap at step 1: kidnap: -50.000000,3.000000"},
       }) {
    std::string err;
    EXPECT_EQ(Ceilsim(base + c.args, &err), 2) << c.args;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << ": " << err;
  }
}

TEST(RelocalizeBenchCliTest, BadValuesExitWith2BeforeMapping) {
  struct Case {
    const char* args;
    const char* message;
  };
  for (const Case& c : {
           Case{" --trials 0", "--trials = 0: must be >= 1"},
           Case{" --frames 0", "--frames = 0: must be >= 1"},
           Case{" --turn 400", "--turn = 400.000000: must be a number of degrees in [-360, 360]"},
           Case{" --turn nan", "must be a number of degrees in [-360, 360]"},
           Case{" --min-frames -1", "--min-frames = -1: must be >= 0"},
           Case{" --world /nonexistent/world.yaml", "/nonexistent/world.yaml"},
       }) {
    std::string err;
    EXPECT_EQ(Ceilsim(std::string("relocalize-bench") + c.args, &err), 2) << c.args;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << ": " << err;
  }
}

TEST(RelocalizeBenchCliTest, SigtermAfterTwoTrialsWritesTheirSummary) {
  // 80 x 60 camera: the map is built in a few seconds of CPU, each trial takes well under one.
  const fs::path scenario = TestDir() / "small.yaml", out = TestDir() / "bench_interrupted",
                 log = TestDir() / "bench_stdout.txt";
  std::ofstream(scenario) << "camera: {width: 80, height: 60}\n";
  fs::remove_all(out);
  fs::remove(log);
  const pid_t pid =
      ceilsim::testing::StartCeilsim({"relocalize-bench", "--scenario", scenario.string(),
                                      "--trials", "1000", "--out", out.string()},
                                     log.string(), "/dev/null");
  ASSERT_GT(pid, 0);
  // Each trial's line is flushed as it ends: wait for the second (trial 1), at most 5 minutes.
  const bool two = ceilsim::testing::WaitUntil(
      [&] { return Slurp(log.string()).find("  trial   1 ") != std::string::npos; },
      std::chrono::minutes(5));
  const int status = ceilsim::testing::SignalAndWait(pid, SIGTERM);
  ASSERT_TRUE(two) << Slurp(log.string());
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  const std::string m = Slurp(out / "metrics.json");
  EXPECT_NE(m.find("\"interrupted\": true"), std::string::npos) << m;
  const size_t at = m.find("\"trials\": ");
  ASSERT_NE(at, std::string::npos) << m;
  const long trials = std::stol(m.substr(at + 10));
  EXPECT_GE(trials, 2);
  EXPECT_LT(trials, 1000);
  // The summary covers the trials done: their lines and the table's count agree.
  const std::string text = Slurp(log);
  EXPECT_NE(text.find("  trial " + std::string(trials - 1 < 10 ? "  " : " ") +
                      std::to_string(trials - 1) + " "),
            std::string::npos);
  EXPECT_EQ(
      text.find("  trial " + std::string(trials < 10 ? "  " : " ") + std::to_string(trials) + " "),
      std::string::npos);
}

}  // namespace
