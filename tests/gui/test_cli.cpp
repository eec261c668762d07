// The `snapshot` and `gui` verbs as a user runs them: PNG of the requested size, deterministic
// bytes, exit code 2 for bad input, and the desktop window under a virtual X server (xvfb-run)
// opening, rendering frames, taking keys and closing cleanly.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace {

const std::string kBin = CEILSIM_BINARY;

struct Result {
  int code = -1;
  std::string out;
};

Result Shell(const std::string& args) {
  Result r;
  const std::string cmd = args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Parses "[a, b, c]" after `key` in the JSON state line.
std::vector<double> Triple(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\": [");
  std::vector<double> v(3, NAN);
  if (at != std::string::npos)
    std::sscanf(json.c_str() + at + key.size() + 5, "%lf, %lf, %lf", &v[0], &v[1], &v[2]);
  return v;
}

TEST(SnapshotCli, WritesADeterministicPngOfTheRequestedSize) {
  const std::string a = Temp("snap_a.png"), b = Temp("snap_b.png");
  for (const std::string& out : {a, b}) {
    const Result r = Shell(kBin + " snapshot --size 640x400 --steps 1 --out " + out);
    ASSERT_EQ(r.code, 0) << r.out;
  }
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(a.c_str(), &w, &h, &n, 3);
  ASSERT_NE(data, nullptr);
  EXPECT_EQ(w, 640);
  EXPECT_EQ(h, 400);
  stbi_image_free(data);
  EXPECT_EQ(ReadAll(a), ReadAll(b)) << "same inputs, same bytes";
}

TEST(SnapshotCli, ScriptDrivesTheRobot) {
  const std::string script = Temp("drive.txt");
  std::ofstream(script) << "# drive forward then turn left\ndrive 0.3\nturn 45\nkey W\n";
  const Result start = Shell(kBin + " snapshot --size 320x200 --print-state --panel range --out " + Temp("s0.png"));
  const Result r = Shell(kBin + " snapshot --size 320x200 --print-state --panel range --script " + script +
                       " --out " + Temp("s1.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto p0 = Triple(start.out, "true"), p1 = Triple(r.out, "true");
  // 0.3 m along the start heading, turn 45 deg, then one W step (0.1 m) along the new heading.
  const double yaw0 = p0[2] * M_PI / 180, yaw1 = yaw0 + M_PI / 4;
  EXPECT_NEAR(p1[0], p0[0] + 0.3 * std::cos(yaw0) + 0.1 * std::cos(yaw1), 1e-5);
  EXPECT_NEAR(p1[1], p0[1] + 0.3 * std::sin(yaw0) + 0.1 * std::sin(yaw1), 1e-5);
  EXPECT_NEAR(std::remainder(p1[2] - p0[2] - 45.0, 360.0), 0.0, 1e-4);
}

TEST(SnapshotCli, BadInputExitsWithCode2) {
  EXPECT_EQ(Shell(kBin + " snapshot --size 12 --out " + Temp("x.png")).code, 2);
  EXPECT_EQ(Shell(kBin + " snapshot --panel sideways --out " + Temp("x.png")).code, 2);
  EXPECT_EQ(Shell(kBin + " snapshot --scenario /nonexistent.yaml --out " + Temp("x.png")).code, 2);
  const std::string bad = Temp("bad_script.txt");
  std::ofstream(bad) << "wait 1\nfly 2\n";
  const Result r = Shell(kBin + " snapshot --script " + bad + " --out " + Temp("x.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad_script.txt:2"), std::string::npos) << r.out;
  EXPECT_EQ(Shell(kBin + " snapshot").code, 2);  // --out is required
}

TEST(DesktopCli, WindowOpensRendersTakesKeysAndClosesUnderXvfb) {
  if (Shell("command -v xvfb-run").code != 0) GTEST_SKIP() << "xvfb-run not installed";
  const std::string script = Temp("desktop.txt");
  std::ofstream(script) << "wait 3\nkey W\nkey W\nkey D\nwait 3\nquit\n";
  const Result start = Shell(kBin + " snapshot --size 64x64 --print-state --out " + Temp("d0.png"));
  const Result r = Shell("xvfb-run -a -s '-screen 0 1280x800x24' " + kBin +
                       " gui --size 900x600 --script " + script + " --frames 2000 --print-state");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto p0 = Triple(start.out, "true"), p1 = Triple(r.out, "true");
  EXPECT_NEAR(std::hypot(p1[0] - p0[0], p1[1] - p0[1]), 0.2, 1e-5) << r.out;  // two W steps
  EXPECT_NEAR(std::remainder(p1[2] - p0[2] + 10.0, 360.0), 0.0, 1e-4);          // D: 10 deg right
  const size_t at = r.out.find("\"ui_frames\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GT(std::atoi(r.out.c_str() + at + 13), 8);
  // Closing after a frame budget also exits cleanly.
  EXPECT_EQ(Shell("xvfb-run -a " + kBin + " gui --frames 5").code, 0);
}

}  // namespace
