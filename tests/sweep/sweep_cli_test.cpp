// `ceilsim sweep` end to end with tiny runs (40x30 camera, five motions): bad specs refused
// before anything runs, a failing run recorded while the sweep goes on, kill -9 and resume
// doing every run exactly once, and collect's tables equal to the runs' metrics.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../common/cli_run.h"

namespace {

namespace fs = std::filesystem;
using ceilsim::testing::RunCeilsim;
using ceilsim::testing::Slurp;

fs::path Dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ceilsim_sweep_cli." + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void Write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// A base scenario of five motions on the default world, 40x30 pixels.
const char* kBase =
    "camera: {width: 40, height: 30, threads: 1}\n"
    "trajectory: [{drive: 0.3}, {turn: 30}, {drive: 0.3}, {turn: -30}, {drive: 0.3}]\n";

int CountDone(const fs::path& out) {
  int n = 0;
  if (!fs::exists(out / "runs")) return 0;
  for (const auto& e : fs::directory_iterator(out / "runs"))
    n += fs::exists(e.path() / "metrics.json");
  return n;
}

int CountLines(const fs::path& p, const std::string& prefix, const std::string& contains = "") {
  std::istringstream in(Slurp(p.string()));
  int n = 0;
  for (std::string l; std::getline(in, l);)
    n += l.rfind(prefix, 0) == 0 && l.find(contains) != std::string::npos;
  return n;
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& p) {  // no quoted fields here
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(Slurp(p.string()));
  for (std::string l; std::getline(in, l);) {
    std::vector<std::string> row;
    std::string cell;
    std::istringstream ls(l);
    while (std::getline(ls, cell, ',')) row.push_back(cell);
    if (!l.empty() && l.back() == ',') row.push_back("");
    rows.push_back(row);
  }
  return rows;
}

TEST(SweepCliTest, BadSpecIsRefusedBeforeAnythingRuns) {
  const fs::path d = Dir("bad");
  Write(d / "base.yaml", kBase);
  Write(d / "value.yaml",
        "verb: run\nbase: base.yaml\ngrid:\n  localization.scan_information_share: [0.3, 2]\n");
  ceilsim::testing::CliRun r =
      RunCeilsim("sweep --spec " + (d / "value.yaml").string() + " --out " + (d / "out1").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("run 0001"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("localization.scan_information_share = 2 is outside [1e-06, 1]"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d / "out1"));  // nothing made, nothing ran

  Write(d / "key.yaml", "verb: run\nbase: base.yaml\ngrid:\n  localization.scan_share: [0.3]\n");
  r = RunCeilsim("sweep --spec " + (d / "key.yaml").string() + " --out " + (d / "out2").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("unknown key 'scan_share'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out2"));

  Write(d / "args.yaml", "verb: run\nbase: base.yaml\nargs: [--frobnicate]\n");
  r = RunCeilsim("sweep --spec " + (d / "args.yaml").string() + " --out " + (d / "out3").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out3"));

  r = RunCeilsim("sweep --spec " + (d / "missing.yaml").string() + " --out " +
                 (d / "out4").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("missing.yaml: cannot open sweep spec"), std::string::npos) << r.err;
  r = RunCeilsim("sweep status " + (d / "nothing").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a sweep folder"), std::string::npos) << r.err;
}

TEST(SweepCliTest, FailedRunIsRecordedAndTheSweepGoesOn) {
  const fs::path d = Dir("fail");
  Write(d / "base.yaml", kBase);
  Write(d / "broken.yaml", "walls: missing_walls.png\nscale: 0.05\n");  // fails when loaded
  Write(d / "spec.yaml", "verb: run\nbase: base.yaml\nworlds: [broken.yaml, default]\n");
  const std::string out = (d / "out").string();
  ceilsim::testing::CliRun r =
      RunCeilsim("sweep --spec " + (d / "spec.yaml").string() + " --out " + out + " --jobs 2");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("run 0000 FAILED, exit 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 runs: 1 done, 1 failed"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out + "/runs/0001/metrics.json"));
  EXPECT_FALSE(fs::exists(out + "/runs/0000/metrics.json"));
  const auto failed = nlohmann::json::parse(Slurp(out + "/runs/0000/failed.json"));
  EXPECT_EQ(failed["exit_code"], 2);
  EXPECT_NE(failed["message"].get<std::string>().find("missing_walls.png"), std::string::npos)
      << failed.dump();
  EXPECT_NE(Slurp(out + "/runs/0000/log.txt").find("missing_walls.png"), std::string::npos);
  r = RunCeilsim("sweep status " + out);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("2 runs (run): 1 done, 1 failed, 0 running, 0 pending"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("failed  0000 (exit 2)"), std::string::npos) << r.out;
  // collect: the failed run is a row with its exit code and no metrics
  r = RunCeilsim("sweep collect " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = ReadCsv(out + "/results.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][3], "status");  // run, world, seed, (no varied key), status, exit_code
  EXPECT_EQ(rows[1][3], "failed");
  EXPECT_EQ(rows[1][4], "2");
  EXPECT_EQ(rows[2][3], "done");
  EXPECT_EQ(rows[2][4], "");
}

TEST(SweepCliTest, KilledSweepResumedDoesEveryRunExactlyOnce) {
  const fs::path d = Dir("kill");
  Write(d / "base.yaml", kBase);
  Write(d / "spec.yaml",
        "verb: run\nbase: base.yaml\nseeds: [1, 2, 3]\ngrid:\n  map.threshold: [0.02, 0.03]\n");
  const fs::path out = d / "out";
  const std::string log = (d / "first.txt").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(CEILSIM_BINARY, CEILSIM_BINARY, "sweep", "--spec", (d / "spec.yaml").c_str(), "--out",
          out.c_str(), "--jobs", "2", (char*)nullptr);
    _exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "local.pid") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // While it runs, a second runner on the same folder is refused (it would run the same runs).
  const ceilsim::testing::CliRun second = RunCeilsim("sweep --spec " + (d / "spec.yaml").string() +
                                                     " --out " + out.string() + " --jobs 2");
  EXPECT_EQ(second.exit_code, 2) << second.out << second.err;
  EXPECT_NE(second.err.find("another sweep runs in this folder (pid " + std::to_string(pid) + ")"),
            std::string::npos)
      << second.err;
  while (CountDone(out) < 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const int done_at_kill = CountDone(out);
  ASSERT_GE(done_at_kill, 1);
  ASSERT_LT(done_at_kill, 6) << "the runs were too fast to kill the sweep in the middle";
  // The children died with the sweep: nothing finishes behind its back.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(CountDone(out), done_at_kill);
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(out / "runs"))
    if (fs::exists(e.path() / "metrics.json"))
      before[e.path().filename()] = Slurp(e.path() / "metrics.json");

  const ceilsim::testing::CliRun r = RunCeilsim("sweep --spec " + (d / "spec.yaml").string() +
                                                " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(std::to_string(done_at_kill) + " done earlier, " +
                       std::to_string(6 - done_at_kill) + " to run"),
            std::string::npos)
      << r.out;
  int folders = 0;
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    ++folders;
    const std::string id = e.path().filename();
    ASSERT_TRUE(fs::exists(e.path() / "metrics.json")) << id;
    const int ends = CountLines(e.path() / "attempts.txt", "end ", "exit 0 done");
    if (before.count(id)) {  // done before the kill: not run again
      EXPECT_EQ(Slurp(e.path() / "metrics.json"), before[id]) << id;
      EXPECT_EQ(CountLines(e.path() / "attempts.txt", "start "), 1) << id;
      EXPECT_LE(ends, 1) << id;  // the kill may land between metrics.json and this line
    } else {
      EXPECT_EQ(ends, 1) << id;  // finished once, in the resumed sweep
    }
    EXPECT_FALSE(fs::exists(e.path() / "out" / "metrics.json")) << id;
  }
  EXPECT_EQ(folders, 6);
  // Resumed again: nothing left to run.
  const ceilsim::testing::CliRun again = RunCeilsim("sweep --spec " + (d / "spec.yaml").string() +
                                                    " --out " + out.string() + " --jobs 2");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.out.find("6 done earlier, 0 to run"), std::string::npos) << again.out;
  // Another sweep into the same folder is refused.
  Write(d / "other.yaml", "verb: run\nbase: base.yaml\nseeds: [1, 2]\n");
  const ceilsim::testing::CliRun other =
      RunCeilsim("sweep --spec " + (d / "other.yaml").string() + " --out " + out.string());
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("holds a different sweep"), std::string::npos) << other.err;
}

TEST(SweepCliTest, CollectTablesEqualTheRunsMetrics) {
  const fs::path d = Dir("collect");
  Write(d / "base.yaml", kBase);
  Write(d / "spec.yaml",
        "verb: run\nbase: base.yaml\nseeds: [1, 2]\ngrid:\n"
        "  localization.scan_information_share: [0.1, 0.3]\n");
  const std::string out = (d / "out").string();
  ceilsim::testing::CliRun r =
      RunCeilsim("sweep --spec " + (d / "spec.yaml").string() + " --out " + out + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  r = RunCeilsim("sweep collect " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each run folder: the exact scenario it ran, its log, its metrics.
  const auto scenario = Slurp(out + "/runs/0003/scenario.yaml");
  EXPECT_NE(scenario.find("seed: 2"), std::string::npos) << scenario;
  EXPECT_NE(scenario.find("scan_information_share: 0.3"), std::string::npos) << scenario;
  EXPECT_TRUE(fs::exists(out + "/runs/0003/log.txt"));
  EXPECT_TRUE(fs::exists(out + "/runs/0003/out/map.ply"));

  const auto rows = ReadCsv(out + "/results.csv");
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::string>& h = rows[0];
  ASSERT_GE(h.size(), 7u);
  EXPECT_EQ(h[0], "run");
  EXPECT_EQ(h[1], "world");
  EXPECT_EQ(h[2], "seed");
  EXPECT_EQ(h[3], "localization.scan_information_share");
  std::map<std::string, std::vector<double>> ate_by_share;
  int compared = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto m = nlohmann::json::parse(Slurp(out + "/runs/" + rows[i][0] + "/metrics.json"));
    EXPECT_EQ(rows[i][2], std::to_string(m["seed"].get<int>()));
    for (size_t c = 6; c < h.size(); ++c) {
      ASSERT_TRUE(m.contains(h[c])) << h[c];
      const auto& v = m[h[c]];
      if (v.is_number()) {
        EXPECT_EQ(std::strtod(rows[i][c].c_str(), nullptr), v.get<double>()) << h[c];
        ++compared;
      } else if (v.is_string()) {
        EXPECT_EQ(rows[i][c], v.get<std::string>()) << h[c];
      } else if (v.is_boolean()) {
        EXPECT_EQ(rows[i][c], v.get<bool>() ? "true" : "false") << h[c];
      } else if (v.is_null()) {
        EXPECT_EQ(rows[i][c], "") << h[c];
      }
    }
    ate_by_share[rows[i][3]].push_back(m["ate.estimate_m"].get<double>());
  }
  EXPECT_GT(compared, 4 * 20);
  // summary: mean and std over the two seeds, worked out from the runs' own metrics
  const auto summary = ReadCsv(out + "/summary.csv");
  EXPECT_EQ(summary[0], (std::vector<std::string>{"world", "localization.scan_information_share",
                                                  "metric", "n", "mean", "std", "min", "max"}));
  int checked = 0;
  for (const auto& row : summary) {
    if (row.size() < 8 || row[2] != "ate.estimate_m") continue;
    const std::vector<double>& a = ate_by_share.at(row[1]);
    ASSERT_EQ(a.size(), 2u);
    EXPECT_EQ(row[3], "2");
    const double mean = (a[0] + a[1]) / 2, sd = std::abs(a[0] - a[1]) / std::sqrt(2.0);
    EXPECT_NEAR(std::strtod(row[4].c_str(), nullptr), mean, 1e-15 * std::max(1.0, mean));
    EXPECT_NEAR(std::strtod(row[5].c_str(), nullptr), sd, 1e-12 * std::max(1e-3, sd));
    EXPECT_EQ(std::strtod(row[6].c_str(), nullptr), std::min(a[0], a[1]));
    EXPECT_EQ(std::strtod(row[7].c_str(), nullptr), std::max(a[0], a[1]));
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  // plots: PNGs, one per numeric metric and key, all embedded in the report
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out + "/plots")) {
    EXPECT_EQ(Slurp(e.path().string()).substr(1, 3), "PNG") << e.path();
    ++pngs;
  }
  EXPECT_TRUE(fs::exists(out + "/plots/ate.estimate_m__localization.scan_information_share.png"));
  EXPECT_GT(pngs, 20);
  const std::string html = Slurp(out + "/report.html");
  size_t embedded = 0;
  for (size_t p = html.find("data:image/png;base64,"); p != std::string::npos;
       p = html.find("data:image/png;base64,", p + 1))
    ++embedded;
  EXPECT_EQ(embedded, size_t(pngs));
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_NE(html.find("<td>ate.estimate_m</td>"), std::string::npos);
}

TEST(SweepCliTest, ExploreAndRelocalizeBenchWriteMetricsInASweep) {
  const fs::path d = Dir("verbs");
  Write(d / "base.yaml", "camera: {width: 40, height: 30, threads: 1}\n");
  Write(d / "explore.yaml",
        "verb: explore\nbase: base.yaml\nargs: [--max-steps, '3']\ngrid:\n"
        "  robot.radius: [0.2, 0.25]\n");
  const std::string out = (d / "explore_out").string();
  ceilsim::testing::CliRun r =
      RunCeilsim("sweep --spec " + (d / "explore.yaml").string() + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << Slurp(out + "/runs/0000/log.txt");
  for (const char* id : {"0000", "0001"}) {
    const auto m = nlohmann::json::parse(Slurp(out + "/runs/" + id + "/metrics.json"));
    EXPECT_EQ(m["steps"], 3) << m.dump();
    EXPECT_EQ(m["camera"], "40x30") << m.dump();
  }
  EXPECT_EQ(nlohmann::json::parse(Slurp(out + "/runs/0001/metrics.json"))["robot_radius_m"], 0.25);

  Write(d / "reloc.yaml",
        "verb: relocalize-bench\nbase: base.yaml\nseeds: [4]\nargs: [--trials, '1', --frames, "
        "'1']\n");
  const std::string rout = (d / "reloc_out").string();
  r = RunCeilsim("sweep --spec " + (d / "reloc.yaml").string() + " --out " + rout);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << Slurp(rout + "/runs/0000/log.txt");
  const auto m = nlohmann::json::parse(Slurp(rout + "/runs/0000/metrics.json"));
  EXPECT_EQ(m["seed"], 4);
  EXPECT_EQ(m["trials"], 1);
  EXPECT_TRUE(m.contains("relocalized"));
}

}  // namespace
