// Parameters panel: every engine parameter with its unit and range, grouped as the scenario
// file groups them. A change is applied at once (camera changes re-render the range image
// while the slider moves; map changes, which clear the map, when the slider is released).
#include <cmath>
#include <cstring>
#include <filesystem>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/pose.h"
#include "gui/ui_app.h"
#ifdef CEILSIM_HAS_SWEEP
#include "ceilsim/sweep/atomic_file.h"
#include "ceilsim/sweep/sweep_results.h"
#include "ceilsim/sweep/sweep_spec.h"
#endif

namespace ceilsim::gui {

namespace {
using K = ParamDef::Kind;
using G = ParamDef::Group;
constexpr double kDeg = 180.0 / kPi;

std::vector<ParamDef> MakeParameters() {
  std::vector<ParamDef> p;
  const auto add = [&p](ParamDef d) { p.push_back(std::move(d)); };
  // Camera.
  add({"camera.width",
       "Width",
       "px",
       K::kInt,
       G::kCamera,
       16,
       1280,
       [](const Scenario& s) { return s.camera.intrinsics.width; },
       [](Scenario& s, double v) { s.camera.intrinsics.width = int(std::lround(v)); },
       {}});
  add({"camera.height",
       "Height",
       "px",
       K::kInt,
       G::kCamera,
       12,
       960,
       [](const Scenario& s) { return s.camera.intrinsics.height; },
       [](Scenario& s, double v) { s.camera.intrinsics.height = int(std::lround(v)); },
       {}});
  add({"camera.hfov",
       "Horizontal FOV",
       "deg",
       K::kFloat,
       G::kCamera,
       10,
       170,
       [](const Scenario& s) { return s.camera.intrinsics.hfov * kDeg; },
       [](Scenario& s, double v) { s.camera.intrinsics.hfov = v / kDeg; },
       {}});
  add({"camera.min_range",
       "Min range",
       "m",
       K::kFloat,
       G::kCamera,
       0.0,
       2.0,
       [](const Scenario& s) { return s.camera.intrinsics.min_range; },
       [](Scenario& s, double v) { s.camera.intrinsics.min_range = v; },
       {}});
  add({"camera.max_range",
       "Max range",
       "m",
       K::kFloat,
       G::kCamera,
       0.5,
       50.0,
       [](const Scenario& s) { return s.camera.intrinsics.max_range; },
       [](Scenario& s, double v) { s.camera.intrinsics.max_range = v; },
       {}});
  add({"camera.method",
       "Cast method",
       "",
       K::kChoice,
       G::kCamera,
       0,
       1,
       [](const Scenario& s) { return double(int(s.camera.method)); },
       [](Scenario& s, double v) {
         s.camera.method = v < 0.5 ? CastMethod::kExact : CastMethod::kMarch;
       },
       {"exact", "march"}});
  add({"camera.march_step",
       "March step",
       "m",
       K::kFloat,
       G::kCamera,
       0.001,
       0.1,
       [](const Scenario& s) { return s.camera.march_step; },
       [](Scenario& s, double v) { s.camera.march_step = v; },
       {},
       true});
  // Sensor mount.
  add({"sensor.height",
       "Sensor height",
       "m",
       K::kFloat,
       G::kSensor,
       0.05,
       2.4,
       [](const Scenario& s) { return s.sensor_height; },
       [](Scenario& s, double v) { s.sensor_height = v; },
       {}});
  add({"sensor.pitch",
       "Sensor pitch",
       "deg",
       K::kFloat,
       G::kSensor,
       -89,
       89,
       [](const Scenario& s) { return s.sensor_pitch * kDeg; },
       [](Scenario& s, double v) { s.sensor_pitch = v / kDeg; },
       {}});
  // Sensor noise.
  add({"noise.seed",
       "Noise seed",
       "",
       K::kInt,
       G::kNoise,
       0,
       1e6,
       [](const Scenario& s) { return double(s.camera.noise.seed); },
       [](Scenario& s, double v) { s.camera.noise.seed = uint64_t(std::llround(v)); },
       {}});
  add({"noise.axial",
       "Axial noise",
       "",
       K::kBool,
       G::kNoise,
       0,
       1,
       [](const Scenario& s) { return s.camera.noise.axial ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.camera.noise.axial = v > 0.5; },
       {}});
  add({"noise.axial_a",
       "Axial a",
       "m",
       K::kFloat,
       G::kNoise,
       0,
       0.05,
       [](const Scenario& s) { return s.camera.noise.axial_a; },
       [](Scenario& s, double v) { s.camera.noise.axial_a = v; },
       {}});
  add({"noise.axial_b",
       "Axial b",
       "1/m",
       K::kFloat,
       G::kNoise,
       0,
       0.05,
       [](const Scenario& s) { return s.camera.noise.axial_b; },
       [](Scenario& s, double v) { s.camera.noise.axial_b = v; },
       {}});
  add({"noise.axial_c",
       "Axial c",
       "m",
       K::kFloat,
       G::kNoise,
       0,
       2,
       [](const Scenario& s) { return s.camera.noise.axial_c; },
       [](Scenario& s, double v) { s.camera.noise.axial_c = v; },
       {}});
  add({"noise.lateral",
       "Lateral noise",
       "",
       K::kBool,
       G::kNoise,
       0,
       1,
       [](const Scenario& s) { return s.camera.noise.lateral ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.camera.noise.lateral = v > 0.5; },
       {}});
  add({"noise.lateral_sigma",
       "Lateral sigma",
       "px",
       K::kFloat,
       G::kNoise,
       0,
       5,
       [](const Scenario& s) { return s.camera.noise.lateral_sigma_px; },
       [](Scenario& s, double v) { s.camera.noise.lateral_sigma_px = v; },
       {}});
  add({"noise.quantize",
       "Quantisation",
       "",
       K::kBool,
       G::kNoise,
       0,
       1,
       [](const Scenario& s) { return s.camera.noise.quantize ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.camera.noise.quantize = v > 0.5; },
       {}});
  add({"noise.quant_coefficient",
       "Quant. coefficient",
       "m/m^2",
       K::kFloat,
       G::kNoise,
       0,
       0.02,
       [](const Scenario& s) { return s.camera.noise.quant_coefficient; },
       [](Scenario& s, double v) { s.camera.noise.quant_coefficient = v; },
       {}});
  add({"noise.quant_step",
       "Quant. step",
       "m",
       K::kFloat,
       G::kNoise,
       0.0001,
       0.05,
       [](const Scenario& s) { return s.camera.noise.quant_step; },
       [](Scenario& s, double v) { s.camera.noise.quant_step = v; },
       {},
       true});
  add({"noise.dropout",
       "Dropout",
       "",
       K::kBool,
       G::kNoise,
       0,
       1,
       [](const Scenario& s) { return s.camera.noise.dropout ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.camera.noise.dropout = v > 0.5; },
       {}});
  add({"noise.dropout_probability",
       "Dropout prob.",
       "",
       K::kFloat,
       G::kNoise,
       0,
       1,
       [](const Scenario& s) { return s.camera.noise.dropout_probability; },
       [](Scenario& s, double v) { s.camera.noise.dropout_probability = v; },
       {}});
  add({"noise.edges",
       "Edge effects",
       "",
       K::kBool,
       G::kNoise,
       0,
       1,
       [](const Scenario& s) { return s.camera.noise.edges ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.camera.noise.edges = v > 0.5; },
       {}});
  add({"noise.edge_threshold",
       "Edge threshold",
       "m",
       K::kFloat,
       G::kNoise,
       0.01,
       2,
       [](const Scenario& s) { return s.camera.noise.edge_threshold; },
       [](Scenario& s, double v) { s.camera.noise.edge_threshold = v; },
       {}});
  add({"noise.edge_missing_probability",
       "Edge missing prob.",
       "",
       K::kFloat,
       G::kNoise,
       0,
       1,
       [](const Scenario& s) { return s.camera.noise.edge_missing_probability; },
       [](Scenario& s, double v) { s.camera.noise.edge_missing_probability = v; },
       {}});
  // Odometry noise.
  add({"odometry.distance_sigma",
       "Distance sigma",
       "m/m",
       K::kFloat,
       G::kOdometry,
       0,
       0.5,
       [](const Scenario& s) { return s.odometry.distance_sigma; },
       [](Scenario& s, double v) { s.odometry.distance_sigma = v; },
       {}});
  add({"odometry.turn_sigma",
       "Turn sigma",
       "rad/rad",
       K::kFloat,
       G::kOdometry,
       0,
       0.5,
       [](const Scenario& s) { return s.odometry.turn_sigma; },
       [](Scenario& s, double v) { s.odometry.turn_sigma = v; },
       {}});
  add({"odometry.yaw_bias",
       "Yaw bias",
       "deg/m",
       K::kFloat,
       G::kOdometry,
       -10,
       10,
       [](const Scenario& s) { return s.odometry.yaw_bias_per_m * kDeg; },
       [](Scenario& s, double v) { s.odometry.yaw_bias_per_m = v / kDeg; },
       {}});
  add({"odometry.seed",
       "Odometry seed",
       "",
       K::kInt,
       G::kOdometry,
       0,
       1e6,
       [](const Scenario& s) { return double(s.odometry.seed); },
       [](Scenario& s, double v) { s.odometry.seed = uint64_t(std::llround(v)); },
       {}});
  // Map.
  add({"map.cell_size",
       "Cell side",
       "m",
       K::kFloat,
       G::kMap,
       0.02,
       1.0,
       [](const Scenario& s) { return s.map.cell_size; },
       [](Scenario& s, double v) { s.map.cell_size = v; },
       {}});
  add({"map.threshold",
       "Merge threshold r",
       "m",
       K::kFloat,
       G::kMap,
       0.001,
       0.2,
       [](const Scenario& s) { return s.map.threshold; },
       [](Scenario& s, double v) { s.map.threshold = v; },
       {},
       true});
  add({"map.weighted",
       "Weighted merge",
       "",
       K::kBool,
       G::kMap,
       0,
       1,
       [](const Scenario& s) { return s.map.weighted ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.map.weighted = v > 0.5; },
       {}});
  add({"map.merge_across_borders",
       "Merge across borders",
       "",
       K::kBool,
       G::kMap,
       0,
       1,
       [](const Scenario& s) { return s.map.merge_across_borders ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.map.merge_across_borders = v > 0.5; },
       {}});
  add({"map.near_filter",
       "Near filter",
       "",
       K::kChoice,
       G::kMap,
       0,
       2,
       [](const Scenario& s) { return double(int(s.map.near_filter)); },
       [](Scenario& s, double v) { s.map.near_filter = NearFilterMode(int(std::lround(v))); },
       {"none", "drop (critical distance)", "pre-average"}});
  // Localization.
  add({"localization.mode",
       "Localization",
       "",
       K::kChoice,
       G::kLocalization,
       0,
       3,
       [](const Scenario& s) { return double(int(s.localization.mode)); },
       [](Scenario& s, double v) { s.localization.mode = LocalizationMode(int(std::lround(v))); },
       {"odometry", "icp", "landmarks", "both"}});
  add({"localization.point_to_plane",
       "Point to plane",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.point_to_plane ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.point_to_plane = v > 0.5; },
       {}});
  add({"localization.frame_to_frame",
       "Frame to frame",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.frame_to_frame ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.frame_to_frame = v > 0.5; },
       {}});
  add({"localization.downsample",
       "Scan voxel",
       "m",
       K::kFloat,
       G::kLocalization,
       0.01,
       0.5,
       [](const Scenario& s) { return s.localization.downsample; },
       [](Scenario& s, double v) { s.localization.downsample = v; },
       {}});
  add({"localization.min_fitness",
       "Min fitness",
       "",
       K::kFloat,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.min_fitness; },
       [](Scenario& s, double v) { s.localization.min_fitness = v; },
       {}});
  add({"localization.max_correspondence",
       "Max correspondence",
       "m",
       K::kFloat,
       G::kLocalization,
       0.01,
       1.0,
       [](const Scenario& s) { return s.localization.max_correspondence; },
       [](Scenario& s, double v) { s.localization.max_correspondence = v; },
       {}});
  add({"localization.max_range",
       "Registration range",
       "m",
       K::kFloat,
       G::kLocalization,
       0.5,
       20,
       [](const Scenario& s) { return s.localization.max_range; },
       [](Scenario& s, double v) { s.localization.max_range = v; },
       {}});
  add({"localization.max_rmse",
       "Max inlier RMSE",
       "m",
       K::kFloat,
       G::kLocalization,
       0.001,
       1,
       [](const Scenario& s) { return s.localization.max_rmse; },
       [](Scenario& s, double v) { s.localization.max_rmse = v; },
       {}});
  add({"localization.rmse_noise_sigmas",
       "RMSE noise allowance",
       "sigma",
       K::kFloat,
       G::kLocalization,
       0,
       10,
       [](const Scenario& s) { return s.localization.rmse_noise_sigmas; },
       [](Scenario& s, double v) { s.localization.rmse_noise_sigmas = v; },
       {}});
  add({"localization.max_normal_angle",
       "Max normal angle",
       "deg",
       K::kFloat,
       G::kLocalization,
       0,
       90,
       [](const Scenario& s) { return Rad2Deg(s.localization.max_normal_angle); },
       [](Scenario& s, double v) { s.localization.max_normal_angle = Deg2Rad(v); },
       {}});
  add({"localization.max_source_variation",
       "Max scan voxel variation",
       "",
       K::kFloat,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.max_source_variation; },
       [](Scenario& s, double v) { s.localization.max_source_variation = v; },
       {}});
  add({"localization.degeneracy_threshold",
       "Degeneracy threshold",
       "",
       K::kFloat,
       G::kLocalization,
       0,
       200,
       [](const Scenario& s) { return s.localization.degeneracy_threshold; },
       [](Scenario& s, double v) { s.localization.degeneracy_threshold = v; },
       {}});
  add({"localization.max_surface_variation",
       "Max surface variation",
       "",
       K::kFloat,
       G::kLocalization,
       0,
       0.34,
       [](const Scenario& s) { return s.localization.max_surface_variation; },
       [](Scenario& s, double v) { s.localization.max_surface_variation = v; },
       {}});
  add({"localization.crease_noise_factor",
       "Crease noise factor",
       "",
       K::kFloat,
       G::kLocalization,
       0,
       4,
       [](const Scenario& s) { return s.localization.crease_noise_factor; },
       [](Scenario& s, double v) { s.localization.crease_noise_factor = v; },
       {}});
  add({"localization.edge_margin_px",
       "Edge margin",
       "px",
       K::kInt,
       G::kLocalization,
       -1,
       10,
       [](const Scenario& s) { return double(s.localization.edge_margin_px); },
       [](Scenario& s, double v) { s.localization.edge_margin_px = int(std::lround(v)); },
       {}});
  add({"localization.smooth_radius_deg",
       "Range smoothing radius",
       "deg",
       K::kFloat,
       G::kLocalization,
       0,
       3,
       [](const Scenario& s) { return s.localization.smooth_radius_deg; },
       [](Scenario& s, double v) { s.localization.smooth_radius_deg = v; },
       {}});
  add({"localization.smooth_tolerance_steps",
       "Smoothing tolerance",
       "steps",
       K::kFloat,
       G::kLocalization,
       0,
       5,
       [](const Scenario& s) { return s.localization.smooth_tolerance_steps; },
       [](Scenario& s, double v) { s.localization.smooth_tolerance_steps = v; },
       {}});
  add({"localization.pose_graph",
       "Pose graph",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.pose_graph ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.pose_graph = v > 0.5; },
       {}});
  add({"localization.keyframe_distance",
       "Keyframe distance",
       "m",
       K::kFloat,
       G::kLocalization,
       0.05,
       2,
       [](const Scenario& s) { return s.localization.keyframe_distance; },
       [](Scenario& s, double v) { s.localization.keyframe_distance = v; },
       {}});
  add({"localization.keyframe_turn",
       "Keyframe turn",
       "deg",
       K::kFloat,
       G::kLocalization,
       1,
       90,
       [](const Scenario& s) { return Rad2Deg(s.localization.keyframe_turn); },
       [](Scenario& s, double v) { s.localization.keyframe_turn = Deg2Rad(v); },
       {}});
  add({"localization.loop_min_travel",
       "Loop min travel",
       "m",
       K::kFloat,
       G::kLocalization,
       0.5,
       50,
       [](const Scenario& s) { return s.localization.loop_min_travel; },
       [](Scenario& s, double v) { s.localization.loop_min_travel = v; },
       {}});
  add({"localization.loop_radius",
       "Loop radius",
       "m",
       K::kFloat,
       G::kLocalization,
       0.1,
       10,
       [](const Scenario& s) { return s.localization.loop_radius; },
       [](Scenario& s, double v) { s.localization.loop_radius = v; },
       {}});
  add({"localization.front_end_edges",
       "Graph chain from front end",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.front_end_edges ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.front_end_edges = v > 0.5; },
       {}});
  add({"localization.rebuild_shift",
       "Target rebuild shift",
       "m",
       K::kFloat,
       G::kLocalization,
       0,
       0.5,
       [](const Scenario& s) { return s.localization.rebuild_shift; },
       [](Scenario& s, double v) { s.localization.rebuild_shift = v; },
       {}});
  add({"localization.depth_weighting",
       "Depth weighting",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.depth_weighting ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.depth_weighting = v > 0.5; },
       {}});
  add({"localization.project_to_surface",
       "Project target to surface",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.project_to_surface ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.project_to_surface = v > 0.5; },
       {}});
  add({"localization.planar",
       "Planar (x, y, yaw)",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.planar ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.planar = v > 0.5; },
       {}});
  add({"localization.motion_prior",
       "Motion prior",
       "",
       K::kBool,
       G::kLocalization,
       0,
       1,
       [](const Scenario& s) { return s.localization.motion_prior ? 1.0 : 0.0; },
       [](Scenario& s, double v) { s.localization.motion_prior = v > 0.5; },
       {}});
  add({"localization.motion_distance_sigma",
       "Believed distance sigma",
       "per m",
       K::kFloat,
       G::kLocalization,
       0,
       0.5,
       [](const Scenario& s) { return s.localization.motion_distance_sigma; },
       [](Scenario& s, double v) { s.localization.motion_distance_sigma = v; },
       {}});
  add({"localization.motion_turn_sigma",
       "Believed turn sigma",
       "deg/rad",
       K::kFloat,
       G::kLocalization,
       0,
       20,
       [](const Scenario& s) { return s.localization.motion_turn_sigma * kDeg; },
       [](Scenario& s, double v) { s.localization.motion_turn_sigma = v / kDeg; },
       {}});
  add({"localization.motion_yaw_per_m",
       "Believed yaw drift",
       "deg/m",
       K::kFloat,
       G::kLocalization,
       0,
       10,
       [](const Scenario& s) { return s.localization.motion_yaw_per_m * kDeg; },
       [](Scenario& s, double v) { s.localization.motion_yaw_per_m = v / kDeg; },
       {}});
  add({"localization.scan_information_share",
       "Scan information share",
       "",
       K::kFloat,
       G::kLocalization,
       0.001,
       1,
       [](const Scenario& s) { return s.localization.scan_information_share; },
       [](Scenario& s, double v) { s.localization.scan_information_share = v; },
       {}});
  // Motion and play.
  add({"motion.max_step_distance",
       "Step distance",
       "m",
       K::kFloat,
       G::kMotion,
       0.01,
       1.0,
       [](const Scenario& s) { return s.max_step_distance; },
       [](Scenario& s, double v) { s.max_step_distance = v; },
       {}});
  add({"motion.max_step_turn",
       "Step turn",
       "deg",
       K::kFloat,
       G::kMotion,
       1,
       90,
       [](const Scenario& s) { return s.max_step_turn * kDeg; },
       [](Scenario& s, double v) { s.max_step_turn = v / kDeg; },
       {}});
  add({"motion.steps_per_second",
       "Steps per second",
       "1/s",
       K::kFloat,
       G::kMotion,
       0.5,
       60,
       [](const Scenario& s) { return s.steps_per_second; },
       [](Scenario& s, double v) { s.steps_per_second = v; },
       {}});
  return p;
}

const char* GroupName(G g) {
  switch (g) {
    case G::kCamera:
      return "Camera";
    case G::kSensor:
      return "Sensor mount";
    case G::kNoise:
      return "Sensor noise";
    case G::kOdometry:
      return "Odometry noise";
    case G::kMap:
      return "Map";
    case G::kLocalization:
      return "Localization";
    case G::kMotion:
      return "Motion";
  }
  return "";
}

#ifdef CEILSIM_HAS_SWEEP
// Saves the scenario at the path above and beside it <stem>_sweep.yaml, a minimal sweep spec
// with the scenario as its base (docs/sweeps.md); the outcome goes to the status line.
void SaveSweepBase(UiApp& app) {
  if (!app.SaveScenarioFile(app.scenario_path)) return;
  std::string spec;
  try {
    // Where Save wrote it (a served UI: a name in its scenarios folder), and the spec beside it
    // under the same rule.
    const std::filesystem::path p(app.files.Scenario(app.scenario_path, true));
    spec = app.files.names_only ? app.files.Scenario(p.stem().string() + "_sweep", true)
                                : (p.parent_path() / (p.stem().string() + "_sweep.yaml")).string();
    WriteFileAtomically(
        spec, sweep::SweepBaseSpec(
                  p.filename().string(), app.edit.seed, "localization.scan_information_share",
                  sweep::FormatNumber(app.edit.localization.scan_information_share)));
  } catch (const std::exception& e) {
    app.status = e.what();
    app.status_is_error = true;
    return;
  }
  app.status = "Saved " + app.scenario_path + " and the sweep spec " + spec;
  app.status_is_error = false;
}
#endif

}  // namespace

const std::vector<ParamDef>& Parameters() {
  static const std::vector<ParamDef> params = MakeParameters();
  return params;
}

const ParamDef* FindParameter(const std::string& name) {
  for (const ParamDef& p : Parameters())
    if (name == p.name) return &p;
  return nullptr;
}

void DrawParametersPanel(UiApp& app) {
  char* path = app.scenario_field;
  if (path[0] == 0)
    std::snprintf(path, sizeof(app.scenario_field), "%s", app.scenario_path.c_str());
  ImGui::SetNextItemWidth(-110);
  if (ImGui::InputText("##scenario", path, sizeof(app.scenario_field))) app.scenario_path = path;
  app.Track("Scenario file");
  if (app.files.names_only && ImGui::IsItemHovered())
    ImGui::SetTooltip(
        app.files.scenarios_dir.empty()
            ? "Scenario files are off in this served UI (ceilsim serve --scenarios DIR)"
            : "A scenario name, saved in and loaded from the server's scenarios folder");
  ImGui::SameLine();
  if (ImGui::Button("Save")) app.SaveScenarioFile(app.scenario_path);
  app.Track("Save scenario");
  ImGui::SameLine();
  if (ImGui::Button("Load")) app.LoadScenarioFile(app.scenario_path);
  app.Track("Load scenario");
#ifdef CEILSIM_HAS_SWEEP
  if (ImGui::Button("Save as sweep base")) SaveSweepBase(app);
  app.Track("Save as sweep base");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Saves the scenario and <name>_sweep.yaml beside it: ceilsim sweep --spec");
#endif
  ImGui::Separator();
  ImGui::BeginChild("params");
  ImGui::PushItemWidth(-150);
  G group = G(-1);
  bool open = false;
  for (const ParamDef& p : Parameters()) {
    if (p.group != group) {
      group = p.group;
      open = ImGui::CollapsingHeader(GroupName(group),
                                     group == G::kCamera ? ImGuiTreeNodeFlags_DefaultOpen : 0);
    }
    if (!open) continue;
    ImGui::PushID(p.name);
    const double value = p.get(app.edit);
    std::string label = std::string(p.label) + (p.unit[0] ? std::string(" [") + p.unit + "]" : "");
    bool changed = false, released = false;
    double next = value;
    switch (p.kind) {
      case K::kFloat: {
        float v = float(value);
        char fmt[32];
        std::snprintf(fmt, sizeof(fmt), "%s", std::abs(p.max) < 0.3 ? "%.4f" : "%.3f");
        changed = ImGui::SliderFloat(label.c_str(), &v, float(p.min), float(p.max), fmt,
                                     p.log_scale ? ImGuiSliderFlags_Logarithmic : 0);
        next = v;
        break;
      }
      case K::kInt: {
        int v = int(std::lround(value));
        changed = ImGui::SliderInt(label.c_str(), &v, int(p.min), int(p.max));
        next = v;
        break;
      }
      case K::kBool: {
        bool v = value > 0.5;
        changed = ImGui::Checkbox(label.c_str(), &v);
        next = v ? 1 : 0;
        break;
      }
      case K::kChoice: {
        int v = int(std::lround(value));
        changed = ImGui::Combo(label.c_str(), &v, p.choices.data(), int(p.choices.size()));
        next = v;
        break;
      }
    }
    released = ImGui::IsItemDeactivatedAfterEdit();
    // The widget's frame only (without its label), so that a script's "click NAME 0.8" lands
    // at 80 % of the slider's travel.
    app.widgets_next[p.name] = WidgetRect{
        ImGui::GetItemRectMin(),
        ImVec2(ImGui::GetItemRectMin().x + ImGui::CalcItemWidth(), ImGui::GetItemRectMax().y)};
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: %g .. %g %s", p.name, p.min, p.max, p.unit);
    if (changed) p.set(app.edit, next);
    // Map settings clear the map: apply them when the edit is finished, everything else now.
    if ((changed && p.group != G::kMap) ||
        (p.group == G::kMap && (released || (changed && p.kind != K::kFloat))))
      app.ApplyParameter(p);
    ImGui::PopID();
  }
  ImGui::PopItemWidth();
  ImGui::EndChild();
}

}  // namespace ceilsim::gui
