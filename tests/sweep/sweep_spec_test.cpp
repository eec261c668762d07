// Sweep specs: grid and zip expansions counted by hand, dotted-key overrides on the YAML tree,
// bad keys and values refused naming the key.
#include "ceilsim/sweep/sweep_spec.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ceilsim/core/error.h"
#include "ceilsim/sim/scenario.h"

namespace ceilsim::sweep {
namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  const fs::path d = fs::temp_directory_path() / ("ceilsim_sweep_spec." + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string ErrorOf(const std::string& spec) {
  try {
    ExpandRuns(ParseSweepSpec(spec, Write("bad_spec.yaml", spec)));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepSpecTest, GridCrossesEveryKeyWithSeedsAndWorlds) {
  // 2 worlds x 3 shares x 2 widths x 2 seeds = 24 runs; seeds innermost, worlds outermost.
  Write("w.yaml", "walls: w.png\nscale: 0.05\n");
  Write("motions.yaml", "trajectory: [{drive: 0.1}]\n");
  const SweepSpec s = ParseSweepSpec(
      "verb: run\nbase: motions.yaml\nworlds: [default, w.yaml]\nseeds: [1, 2]\ngrid:\n"
      "  localization.scan_information_share: [0.1, 0.3, 0.5]\n  camera.width: [40, 80]\n",
      Write("grid.yaml", ""));
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.Keys(),
            (std::vector<std::string>{"localization.scan_information_share", "camera.width"}));
  const std::vector<SweepRun> runs = ExpandRuns(s);
  ASSERT_EQ(runs.size(), 24u);
  EXPECT_EQ(runs[0].id, "0000");
  EXPECT_EQ(runs[23].id, "0023");
  EXPECT_EQ(runs[0].world, "default");
  EXPECT_EQ(runs[12].world, (Dir() / "w.yaml").string());
  EXPECT_EQ(runs[0].seed, 1u);
  EXPECT_EQ(runs[1].seed, 2u);
  // run 3 = world 0, share 0.1, width 80, seed 2; run 4 = share 0.3, width 40, seed 1
  EXPECT_EQ(runs[3].values,
            (std::vector<std::pair<std::string, std::string>>{
                {"localization.scan_information_share", "0.1"}, {"camera.width", "80"}}));
  EXPECT_EQ(runs[4].values[0].second, "0.3");
  EXPECT_EQ(runs[4].values[1].second, "40");
  const Scenario sc = ParseScenario(runs[3].scenario_yaml, "run3");
  EXPECT_EQ(sc.seed, 2u);
  EXPECT_EQ(sc.camera.intrinsics.width, 80);
  EXPECT_DOUBLE_EQ(sc.localization.scan_information_share, 0.1);
  EXPECT_EQ(runs[3].command,
            (std::vector<std::string>{"run", "--scenario", "scenario.yaml", "--out", "out"}));
}

TEST(SweepSpecTest, ZipPairsListsAndCrossesThemWithTheGrid) {
  // zip of 3 pairs x grid of 2 x 1 seed (the base's) = 6 runs.
  const std::string base = Write("base.yaml", "seed: 7\ncamera: {width: 40, height: 30}\n");
  const SweepSpec s = ParseSweepSpec(
      "verb: run\nbase: base.yaml\ngrid:\n  map.threshold: [0.02, 0.03]\n"
      "zip:\n  camera.width: [40, 80, 160]\n  camera.height: [30, 60, 120]\n",
      Write("zip.yaml", ""));
  EXPECT_EQ(s.base_path, base);
  const std::vector<SweepRun> runs = ExpandRuns(s);
  ASSERT_EQ(runs.size(), 6u);
  for (const SweepRun& r : runs) EXPECT_EQ(r.seed, 7u);
  const Scenario last = ParseScenario(runs[5].scenario_yaml, "run5");
  EXPECT_EQ(last.camera.intrinsics.width, 160);
  EXPECT_EQ(last.camera.intrinsics.height, 120);
  EXPECT_DOUBLE_EQ(last.map.threshold, 0.03);
  const Scenario second = ParseScenario(runs[1].scenario_yaml, "run1");
  EXPECT_EQ(second.camera.intrinsics.width, 80);
  EXPECT_EQ(second.camera.intrinsics.height, 60);
  EXPECT_DOUBLE_EQ(second.map.threshold, 0.02);
  // Two zip groups are two axes: 2 x 3 = 6.
  const SweepSpec two = ParseSweepSpec(
      "verb: run\nzip:\n  - {camera.width: [40, 80], camera.height: [30, 60]}\n"
      "  - {map.threshold: [0.01, 0.02, 0.03], map.cell_size: [0.1, 0.2, 0.3]}\n",
      Write("zip2.yaml", ""));
  EXPECT_EQ(ExpandRuns(two).size(), 6u);
}

TEST(SweepSpecTest, UnknownKeysAndBadValuesAreRefusedNamingTheKey) {
  std::string e = ErrorOf("verb: run\ngrid:\n  localization.scan_info_share: [0.1]\n");
  EXPECT_NE(e.find("unknown key 'scan_info_share'"), std::string::npos) << e;
  EXPECT_NE(e.find("run 0000"), std::string::npos) << e;
  e = ErrorOf("verb: run\ngrid:\n  localization.scan_information_share: [0.3, 2]\n");
  EXPECT_NE(e.find("localization.scan_information_share = 2"), std::string::npos) << e;
  EXPECT_NE(e.find("run 0001"), std::string::npos) << e;
  e = ErrorOf("verb: run\ngrid:\n  camera.width: [forty]\n");
  EXPECT_NE(e.find("camera.width"), std::string::npos) << e;
  e = ErrorOf("verb: fly\n");
  EXPECT_NE(e.find(".verb = 'fly'"), std::string::npos) << e;
  e = ErrorOf("verb: run\nseed: [1]\n");
  EXPECT_NE(e.find("unknown key 'seed'"), std::string::npos) << e;
  e = ErrorOf("verb: run\nseeds: [1, -2]\n");
  EXPECT_NE(e.find("seeds[1] = -2"), std::string::npos) << e;
  e = ErrorOf("verb: run\nzip:\n  camera.width: [40, 80]\n  camera.height: [30]\n");
  EXPECT_NE(e.find("'camera.height' has 1 values, 'camera.width' has 2"), std::string::npos) << e;
  e = ErrorOf("verb: run\ngrid:\n  camera.width: 40\n");
  EXPECT_NE(e.find("grid.camera.width: expected a non-empty list"), std::string::npos) << e;
  e = ErrorOf("verb: run\ngrid:\n  seed: [1, 2]\n");
  EXPECT_NE(e.find("'seed' is set by the spec's seeds"), std::string::npos) << e;
  e = ErrorOf("verb: run\nworlds: [nowhere.yaml]\n");
  EXPECT_NE(e.find("nowhere.yaml' does not exist"), std::string::npos) << e;
  e = ErrorOf("verb: run\nbase: missing_base.yaml\n");
  EXPECT_NE(e.find("missing_base.yaml"), std::string::npos) << e;
  e = ErrorOf("verb: run\nargs: [--out, x]\n");
  EXPECT_NE(e.find("'--out' is set by the sweep"), std::string::npos) << e;
  e = ErrorOf("verb: run\ngrid:\n  camera.width: [40]\nzip:\n  camera.width: [80]\n");
  EXPECT_NE(e.find("'camera.width' is varied twice"), std::string::npos) << e;
  Write("w2.yaml", "walls: w.png\nscale: 0.05\n");
  e = ErrorOf("verb: run\nworlds: [w2.yaml]\n");  // the default scenario's tour elsewhere
  EXPECT_NE(e.find("trajectory 'tour' is the default world's tour"), std::string::npos) << e;
  e = ErrorOf("verb: run\ngrid:\n  odometry.distance_sigma.x: [1]\n");
  EXPECT_FALSE(e.empty());
}

TEST(SweepSpecTest, DottedKeysCreateMappingsAndKeepANoisePreset) {
  EXPECT_EQ(SetDottedKey("", "a.b.c", "3", "t"), "a:\n  b:\n    c: 3\n");
  EXPECT_EQ(SetDottedKey("a: {x: 1}\n", "a.y", "[1, 2]", "t"), "a: {x: 1, y: [1, 2]}\n");
  EXPECT_EQ(SetDottedKey("noise: kinect\n", "noise.axial_a", "0.002", "t"),
            "noise:\n  preset: kinect\n  axial_a: 0.002\n");
  try {
    SetDottedKey("camera: 3\n", "camera.width", "40", "t");
    FAIL() << "a scalar is not a mapping";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'camera' is '3', not a mapping"), std::string::npos)
        << e.what();
  }
  const Scenario s =
      ParseScenario(SetDottedKey("noise: kinect\n", "noise.axial_a", "0.002", "t"), "t");
  EXPECT_DOUBLE_EQ(s.camera.noise.axial_a, 0.002);
  EXPECT_TRUE(s.camera.noise.lateral);  // still the kinect preset's stages
}

TEST(SweepSpecTest, RelativeWorldOfTheBaseBecomesAbsolute) {
  fs::create_directories(Dir() / "sub");
  Write("sub/world.yaml", "walls: w.png\nscale: 0.05\n");
  Write("sub/base.yaml", "world: world.yaml\ntrajectory: [{drive: 0.1}]\n");
  const std::vector<SweepRun> runs =
      ExpandRuns(ParseSweepSpec("verb: run\nbase: sub/base.yaml\n", Write("rel.yaml", "")));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].world, (Dir() / "sub" / "world.yaml").string());
  EXPECT_EQ(ParseScenario(runs[0].scenario_yaml, "elsewhere/scenario.yaml").world,
            (Dir() / "sub" / "world.yaml").string());
}

TEST(SweepSpecTest, ExploreTakesTheWorldAndCameraOnItsCommandLine) {
  const std::vector<SweepRun> runs = ExpandRuns(
      ParseSweepSpec("verb: explore\nargs: [--max-steps, '5']\ngrid:\n  camera.width: [64]\n",
                     Write("explore.yaml", "")));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].command, (std::vector<std::string>{"explore", "--scenario", "scenario.yaml",
                                                       "--out", "out", "--world", "default",
                                                       "--camera", "64x240", "--max-steps", "5"}));
}

TEST(SweepSpecTest, TheShippedShareStudyIsThirtyRuns) {  // docs/sweeps/localization_share.yaml
  const std::vector<SweepRun> runs = ExpandRuns(
      LoadSweepSpec(std::string(CEILSIM_SOURCE_DIR) + "/docs/sweeps/localization_share.yaml"));
  ASSERT_EQ(runs.size(), 30u);  // 5 shares x 6 seeds
  EXPECT_EQ(runs[29].seed, 6u);
  EXPECT_EQ(runs[29].values[0].second, "1.0");
  EXPECT_TRUE(ParseScenario(runs[29].scenario_yaml, "run").tour);
}

TEST(SweepSpecTest, SweepBaseSpecExpandsToOneRun) {
  Write("saved.yaml", "seed: 3\n");
  const std::string text =
      SweepBaseSpec("saved.yaml", 3, "localization.scan_information_share", "0.3");
  const SweepSpec s = ParseSweepSpec(text, Write("saved_sweep.yaml", text));
  const std::vector<SweepRun> runs = ExpandRuns(s);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].seed, 3u);
  EXPECT_EQ(runs[0].values[0].first, "localization.scan_information_share");
  EXPECT_EQ(runs[0].values[0].second, "0.3");
}

}  // namespace
}  // namespace ceilsim::sweep
