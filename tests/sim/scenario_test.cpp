#include "ceilsim/sim/scenario.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

// Each test process its own folder: CTest runs these tests in parallel processes.
std::filesystem::path Dir() {
  return std::filesystem::temp_directory_path() /
         ("ceilsim_scenario_test." + std::to_string(::getpid()));
}

std::string Write(const std::string& name, const std::string& text) {
  const auto dir = Dir();
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& yaml) {
  try {
    LoadScenario(Write("bad.yaml", yaml));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, SaveLoadRoundTrip) {
  Scenario s = DefaultScenario();
  s.seed = 9;
  s.camera.intrinsics.width = 160;
  s.map.threshold = 0.03;
  s.localization.motion_prior = false;
  s.localization.motion_turn_sigma = Deg2Rad(3.0);
  s.localization.motion_yaw_per_m = Deg2Rad(0.25);
  s.localization.scan_information_share = 0.2;
  s.localization.crease_noise_factor = 0.5;
  s.localization.target_refresh_growth = 1.5;
  s.localization.target_update_every = 7;
  s.localization.icp_target_fused = true;
  s.localization.pose_graph = true;
  s.localization.keyframe_distance = 0.5;
  s.localization.keyframe_turn = Deg2Rad(15.0);
  s.localization.loop_min_travel = 3.0;
  s.localization.loop_radius = 2.0;
  s.localization.rebuild_shift = 0.01;
  s.localization.smooth_radius_deg = 1.25;
  s.localization.smooth_tolerance_steps = 2.5;
  s.localization.depth_quant_coefficient = 0.002;
  s.localization.max_normal_angle = Deg2Rad(45.0);
  s.localization.max_source_variation = 0.2;
  s.localization.rmse_noise_sigmas = 2.0;
  s.localization.front_end_edges = false;
  s.tour = false;
  s.motions = {{Motion::Kind::kDrive, 1.5, {}},
               {Motion::Kind::kTurn, kPi / 2, {}},
               {Motion::Kind::kKidnap, 0, {3, 6, kPi}}};
  const std::string path = Write("rt.yaml", "");
  SaveScenario(s, path);
  const Scenario b = LoadScenario(path);
  EXPECT_EQ(b.seed, 9u);
  EXPECT_EQ(b.camera.intrinsics.width, 160);
  EXPECT_DOUBLE_EQ(b.map.threshold, 0.03);
  ASSERT_EQ(b.motions.size(), 3u);
  EXPECT_DOUBLE_EQ(b.motions[0].value, 1.5);
  EXPECT_NEAR(b.motions[1].value, kPi / 2, 1e-12);
  EXPECT_NEAR(b.motions[2].target.yaw, kPi, 1e-12);
  EXPECT_FALSE(b.localization.motion_prior);
  EXPECT_NEAR(b.localization.motion_turn_sigma, Deg2Rad(3.0), 1e-12);
  EXPECT_NEAR(b.localization.motion_yaw_per_m, Deg2Rad(0.25), 1e-12);
  EXPECT_DOUBLE_EQ(b.localization.scan_information_share, 0.2);
  EXPECT_DOUBLE_EQ(b.localization.crease_noise_factor, 0.5);
  EXPECT_DOUBLE_EQ(b.localization.target_refresh_growth, 1.5);
  EXPECT_EQ(b.localization.target_update_every, 7);
  EXPECT_TRUE(b.localization.icp_target_fused);
  EXPECT_TRUE(b.localization.pose_graph);
  EXPECT_DOUBLE_EQ(b.localization.keyframe_distance, 0.5);
  EXPECT_NEAR(b.localization.keyframe_turn, Deg2Rad(15.0), 1e-12);
  EXPECT_DOUBLE_EQ(b.localization.loop_min_travel, 3.0);
  EXPECT_DOUBLE_EQ(b.localization.loop_radius, 2.0);
  EXPECT_DOUBLE_EQ(b.localization.rebuild_shift, 0.01);
  EXPECT_DOUBLE_EQ(b.localization.smooth_radius_deg, 1.25);
  EXPECT_DOUBLE_EQ(b.localization.smooth_tolerance_steps, 2.5);
  EXPECT_DOUBLE_EQ(b.localization.depth_quant_coefficient, 0.002);
  EXPECT_NEAR(b.localization.max_normal_angle, Deg2Rad(45.0), 1e-12);
  EXPECT_DOUBLE_EQ(b.localization.max_source_variation, 0.2);
  EXPECT_DOUBLE_EQ(b.localization.rmse_noise_sigmas, 2.0);
  EXPECT_FALSE(b.localization.front_end_edges);
  EXPECT_EQ(ScenarioToYaml(b), ScenarioToYaml(s));
}

TEST(ScenarioTest, BadInputNamesFileKeyAndValue) {
  EXPECT_NE(ErrorOf("camra: {}\n").find("unknown key 'camra'"), std::string::npos);
  const std::string e = ErrorOf("camera: {hfov_deg: 200}\n");
  EXPECT_NE(e.find("bad.yaml.camera.hfov_deg = 200"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("map: {threshold: 0.5, cell_size: 0.1}\n").find("threshold"),
            std::string::npos);
  EXPECT_NE(ErrorOf("trajectory: [{fly: 2}]\n").find("unknown motion 'fly'"), std::string::npos);
  EXPECT_NE(ErrorOf("noise: loud\n").find("'loud'"), std::string::npos);
  EXPECT_NE(ErrorOf("camera: {width: abc}\n").find("camera.width"), std::string::npos);
  EXPECT_NE(ErrorOf("seed: [1\n").find("YAML error"), std::string::npos);
  EXPECT_THROW(LoadScenario("/nonexistent/x.yaml"), InputError);
  // The registration keys: range checks name the key and the value.
  EXPECT_NE(ErrorOf("localization: {edge_margin_px: 99}\n").find("edge_margin_px = 99"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {normal_neighbours: 2}\n").find("normal_neighbours = 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {max_surface_variation: 2}\n").find("max_surface_variation"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {degeneracy_threshold: -1}\n").find("degeneracy_threshold"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {depth_sigma_a: 0}\n").find("depth_sigma_a = 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {source_centroids: maybe}\n").find("source_centroids"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {scan_information_share: 0}\n").find("scan_information_share"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {motion_distance_sigma: -0.1}\n").find("motion_distance_sigma"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {motion_turn_sigma_deg_per_rad: -1}\n")
                .find("motion_turn_sigma_deg_per_rad"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {target_refresh_growth: 0.5}\n").find("target_refresh_growth"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {target_update_every: 0}\n").find("target_update_every = 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {icp_target: surfels}\n").find("icp_target = 'surfels'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("map: {method: report}\nlocalization: {icp_target: fused}\n")
                .find("icp_target = fused needs map.method fused"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {crease_noise_factor: -1}\n").find("crease_noise_factor"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {motion_prior: sometimes}\n").find("motion_prior"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {pose_graph: yes please}\n").find("pose_graph"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {keyframe_distance: 0}\n").find("keyframe_distance = 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {keyframe_turn_deg: 200}\n").find("keyframe_turn_deg = 200"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {loop_radius: -2}\n").find("loop_radius = -2"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {rebuild_shift: -1}\n").find("rebuild_shift"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {smooth_radius_deg: -1}\n").find("smooth_radius_deg = -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {smooth_tolerance_steps: -1}\n").find("smooth_tolerance_steps"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {depth_quant_coefficient: 2}\n").find("depth_quant_coefficient"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {max_normal_angle_deg: 95}\n").find("max_normal_angle_deg = 95"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {max_source_variation: -0.1}\n").find("max_source_variation"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {rmse_noise_sigmas: -1}\n").find("rmse_noise_sigmas = -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf("localization: {front_end_edges: often}\n").find("front_end_edges"),
            std::string::npos);
  // Set in code, the same checks run in Validate and name the key.
  Scenario s = DefaultScenario();
  s.localization.rmse_noise_sigmas = -1.0;
  try {
    s.Validate();
    ADD_FAILURE() << "no error";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("localization.rmse_noise_sigmas = -1"),
              std::string::npos)
        << err.what();
  }
  s = DefaultScenario();
  s.localization.max_source_variation = -0.5;
  EXPECT_THROW(s.Validate(), InputError);
  s = DefaultScenario();
  s.localization.max_normal_angle = 2.0;
  EXPECT_THROW(s.Validate(), InputError);
}

// The fused map's keys: out of range or inconsistent values name the key and the value.
TEST(ScenarioTest, FusedMapOptionsOutOfRangeAreRefusedWithTheKey) {
  EXPECT_EQ(DefaultScenario().map.method, MapMethod::kFused);
  EXPECT_NE(ErrorOf("map: {method: tsdf}\n").find("method = 'tsdf'"), std::string::npos);
  std::string e = ErrorOf("map: {gate_sigmas: -1}\n");
  EXPECT_NE(e.find("bad.yaml.map.gate_sigmas = -1"), std::string::npos) << e;
  e = ErrorOf("map: {gate_sigmas: 0}\n");
  EXPECT_NE(e.find("gate_sigmas = 0"), std::string::npos) << e;
  e = ErrorOf("map: {surfel_size: 0.2, cell_size: 0.1}\n");  // larger than the cell
  EXPECT_NE(e.find("surfel_size = 0.2"), std::string::npos) << e;
  EXPECT_NE(e.find("cell_size"), std::string::npos) << e;
  e = ErrorOf("map: {confirm_frames: 0}\n");
  EXPECT_NE(e.find("confirm_frames = 0"), std::string::npos) << e;
  e = ErrorOf("map: {timeout_frames: -3}\n");
  EXPECT_NE(e.find("timeout_frames = -3"), std::string::npos) << e;
  e = ErrorOf("map: {max_incidence_deg: 90}\n");
  EXPECT_NE(e.find("max_incidence_deg = 90"), std::string::npos) << e;
  e = ErrorOf("map: {keep_max_sigma: -0.01}\n");
  EXPECT_NE(e.find("bad.yaml.map.keep_max_sigma = -0.01"), std::string::npos) << e;
  e = ErrorOf("map: {keep_novel: maybe}\n");
  EXPECT_NE(e.find("keep_novel"), std::string::npos) << e;
  e = ErrorOf("map: {sensor: {axial_a: -0.001}}\n");  // a negative weight's sigma
  EXPECT_NE(e.find("map.sensor.axial_a = -0.001"), std::string::npos) << e;
  e = ErrorOf(
      "map: {sensor: {axial_a: 0, axial_b: 0, lateral_px: 0, quant_coefficient: 0, "
      "min_sigma: 0}}\n");  // every weight infinite
  EXPECT_NE(e.find("sensor.min_sigma = 0"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("map: {sensor: {axial: 1}}\n").find("unknown key 'axial'"), std::string::npos);
}

TEST(ScenarioTest, FusedMapOptionsRoundTripAndTheBeliefFollowsTheCamera) {
  const Scenario a = ParseScenario(
      "map: {method: fused, surfel_size: 0.025, gate_sigmas: 2.5, confirm_frames: 3, "
      "timeout_frames: 9, max_normal_angle_deg: 45, max_incidence_deg: 70, normal_stride: 1, "
      "keep_novel: false, keep_max_sigma: 0.004}\n",
      "a.yaml");
  const Scenario b = ParseScenario(ScenarioToYaml(a), "b.yaml");
  EXPECT_EQ(b.map.method, MapMethod::kFused);
  EXPECT_DOUBLE_EQ(b.map.fused.surfel_size, 0.025);
  EXPECT_DOUBLE_EQ(b.map.fused.gate_sigmas, 2.5);
  EXPECT_EQ(b.map.fused.confirm_frames, 3);
  EXPECT_EQ(b.map.fused.timeout_frames, 9);
  EXPECT_NEAR(b.map.fused.max_normal_angle, 45 * kPi / 180, 1e-12);
  EXPECT_NEAR(b.map.fused.max_incidence, 70 * kPi / 180, 1e-12);
  EXPECT_EQ(b.map.fused.normal_stride, 1);
  EXPECT_FALSE(b.map.fused.keep_novel);
  EXPECT_DOUBLE_EQ(b.map.fused.keep_max_sigma, 0.004);
  // The map runs on the scenario's thread count.
  EXPECT_EQ(ResolvedMapOptions(b).fused.threads, b.camera.threads);
  // The belief is the camera's noise model unless map.sensor is given.
  const PointMapOptions r = ResolvedMapOptions(b);
  EXPECT_DOUBLE_EQ(r.fused.sensor.axial_a, b.camera.noise.axial_a);
  EXPECT_DOUBLE_EQ(r.fused.sensor.lateral_px, b.camera.noise.lateral_sigma_px);
  const Scenario quiet = ParseScenario("noise: none\n", "q.yaml");
  EXPECT_EQ(ResolvedMapOptions(quiet).fused.sensor.axial_a, 0.0);
  EXPECT_GT(ResolvedMapOptions(quiet).fused.sensor.min_sigma, 0.0);
  const Scenario given = ParseScenario("map: {sensor: {axial_a: 0.003, axial_b: 0}}\n", "g.yaml");
  EXPECT_DOUBLE_EQ(ResolvedMapOptions(given).fused.sensor.axial_a, 0.003);
  EXPECT_DOUBLE_EQ(ResolvedMapOptions(given).fused.sensor.axial_b, 0.0);
  const Scenario back = ParseScenario(ScenarioToYaml(given), "h.yaml");
  EXPECT_DOUBLE_EQ(ResolvedMapOptions(back).fused.sensor.axial_a, 0.003);
}

TEST(ScenarioTest, SplitMotionsKeepsTotals) {
  const auto m =
      SplitMotions({{Motion::Kind::kDrive, 0.35, {}}, {Motion::Kind::kTurn, -0.5, {}}}, 0.1, 0.2);
  ASSERT_EQ(m.size(), 4u + 3u);
  double d = 0, t = 0;
  for (const Motion& x : m) (x.kind == Motion::Kind::kDrive ? d : t) += x.value;
  EXPECT_NEAR(d, 0.35, 1e-12);
  EXPECT_NEAR(t, -0.5, 1e-12);
}

TEST(ScenarioTest, RelativeWorldPathIsRelativeToTheFile) {
  const Scenario s =
      LoadScenario(Write("rel.yaml", "world: worlds/w.yaml\ntrajectory: [{drive: 1}]\n"));
  EXPECT_EQ(s.world, (Dir() / "worlds/w.yaml").string());
}

TEST(ScenarioTest, ParseScenarioFromText) {
  const Scenario s = ParseScenario(
      "seed: 7\nworld: plans/box.yaml\nlocalization:\n  max_range: 3.5\n", "/sweeps/a/s.yaml");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.world, "/sweeps/a/plans/box.yaml");
  EXPECT_DOUBLE_EQ(s.localization.max_range, 3.5);
  EXPECT_EQ(s.source, "/sweeps/a/s.yaml");
  EXPECT_EQ(ParseScenario("", "<text>").seed, DefaultScenario().seed);
  try {
    ParseScenario("localization:\n  max_rang: 3\n", "<python>");
    FAIL() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("<python>"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_rang"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseScenario("seed: [1\n", "<text>"), InputError);
}

// Found by fuzz_scenario (fuzz/corpus/scenario/crash-explicit-null-key): a key that is not a
// scalar (YAML's explicit "? " key) made ~Fields throw a yaml-cpp exception: std::terminate.
TEST(ScenarioTest, KeysThatAreNotScalarsAreUnknownKeys) {
  const auto error = [](const std::string& yaml) -> std::string {
    try {
      ParseScenario(yaml, "<text>");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error("seed: 3\n?\n"), "<text>: unknown key '(nothing)'");
  EXPECT_NE(error("noise:\n  preset: kinect\n  ?\n").find("unknown key '(nothing)'"),
            std::string::npos);
  EXPECT_EQ(error("? [a, b]\n: 1\n"), "<text>: unknown key '(a list)'");
  EXPECT_EQ(error("trajectory:\n  - {? {a: 1}: 2}\n"),
            "<text>.trajectory[0]: unknown motion '(a map)'");
}

// Found by fuzz_scenario (fuzz/corpus/scenario/crash-world-path-with-cr): a world path ending in
// carriage returns was written as a plain scalar and read back without them.
TEST(ScenarioTest, WorldPathWithControlCharactersRoundTrips) {
  const Scenario s = ParseScenario("world: \"d\\r\\r\"\n", "/tmp/x/s.yaml");
  ASSERT_EQ(s.world, "/tmp/x/d\r\r");
  const std::string yaml = ScenarioToYaml(s);
  EXPECT_EQ(ParseScenario(yaml, "/tmp/x/s.yaml").world, s.world);
  EXPECT_EQ(ScenarioToYaml(ParseScenario(yaml, "/tmp/x/s.yaml")), yaml);
  EXPECT_EQ(ScenarioToYaml(DefaultScenario()).rfind("world: default\n", 0), 0u);  // plain as before
}

}  // namespace
}  // namespace ceilsim
