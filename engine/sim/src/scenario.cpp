#include "ceilsim/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"

namespace ceilsim {
namespace {

// A map key as text; a key that is not a scalar (YAML's "? [a, b]: 1") is named by its kind,
// as as<std::string>() would throw on it (from ~Fields: std::terminate, found by fuzz_scenario).
std::string KeyText(const YAML::Node& key) {
  if (key.IsScalar()) return key.Scalar();
  return key.IsSequence() ? "(a list)" : key.IsMap() ? "(a map)" : "(nothing)";
}

// Reads typed fields from one YAML map, naming file and key in every error; unknown keys are
// errors (a misspelt key would otherwise silently leave a default in place).
class Fields {
 public:
  Fields(const YAML::Node& node, std::string where) : node_(node), where_(std::move(where)) {
    if (!node.IsMap()) throw InputError(where_ + ": expected a mapping");
  }
  ~Fields() noexcept(false) {
    if (std::uncaught_exceptions()) return;
    for (const auto& kv : node_) {
      const std::string key = KeyText(kv.first);
      if (!used_.count(key)) throw InputError(where_ + ": unknown key '" + key + "'");
    }
  }
  bool Has(const std::string& key) {
    used_.insert(key);
    return bool(node_[key]);
  }
  template <typename T>
  void Get(const std::string& key, T* out) {
    if (!Has(key)) return;
    try {
      *out = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      throw InputError(where_ + "." + key + ": '" + Dump(node_[key]) + "' has the wrong type");
    }
  }
  void Number(const std::string& key, double* out, double lo, double hi, double scale = 1.0) {
    if (!Has(key)) return;
    double v = 0;
    Get(key, &v);
    if (!std::isfinite(v) || v < lo || v > hi)
      throw InputError(where_ + "." + key + " = " + Dump(node_[key]) + " is outside [" + Str(lo) +
                       ", " + Str(hi) + "]");
    *out = v * scale;
  }
  YAML::Node Node(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  std::string Sub(const std::string& key) const { return where_ + "." + key; }
  static std::string Dump(const YAML::Node& n) {
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
  }
  static std::string Str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

 private:
  YAML::Node node_;
  std::string where_;
  std::set<std::string> used_;
};

void ReadNoise(const YAML::Node& n, const std::string& where, uint64_t seed, SensorNoise* noise) {
  if (n.IsScalar()) {
    const std::string v = n.as<std::string>();
    if (v == "none")
      *noise = SensorNoise{};
    else if (v == "kinect")
      *noise = SensorNoise::Kinect(seed);
    else
      throw InputError(where + " = '" + v + "' is not none, kinect or a mapping");
    noise->seed = seed;
    return;
  }
  Fields f(n, where);
  if (f.Has("preset")) ReadNoise(f.Node("preset"), f.Sub("preset"), seed, noise);
  noise->seed = seed;
  f.Get("axial", &noise->axial);
  f.Number("axial_a", &noise->axial_a, 0, 1);
  f.Number("axial_b", &noise->axial_b, 0, 1);
  f.Number("axial_c", &noise->axial_c, 0, 10);
  f.Get("lateral", &noise->lateral);
  f.Number("lateral_sigma_px", &noise->lateral_sigma_px, 0, 10);
  f.Get("quantize", &noise->quantize);
  f.Number("quant_coefficient", &noise->quant_coefficient, 0, 1);
  f.Number("quant_step", &noise->quant_step, 0, 1);
  f.Get("dropout", &noise->dropout);
  f.Number("dropout_probability", &noise->dropout_probability, 0, 1);
  f.Get("edges", &noise->edges);
  f.Number("edge_threshold", &noise->edge_threshold, 0, 100);
  f.Number("edge_missing_probability", &noise->edge_missing_probability, 0, 1);
}

Motion ReadMotion(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap() || n.size() != 1)
    throw InputError(where +
                     ": a motion is one of {drive: m}, {turn: deg}, {height: m}, "
                     "{pitch: deg}, {measure: true}, {kidnap: [x, y, yaw_deg]}, {lost: true}");
  const std::string key = KeyText(n.begin()->first);
  const YAML::Node v = n.begin()->second;
  Motion m;
  auto number = [&]() {
    try {
      const double d = v.as<double>();
      if (!std::isfinite(d) || std::abs(d) > 1e4)
        throw InputError(where + "." + key + " is out of range");
      return d;
    } catch (const YAML::Exception&) {
      throw InputError(where + "." + key + ": '" + Fields::Dump(v) + "' is not a number");
    }
  };
  if (key == "drive")
    m = {Motion::Kind::kDrive, number(), {}};
  else if (key == "turn")
    m = {Motion::Kind::kTurn, Deg2Rad(number()), {}};
  else if (key == "height")
    m = {Motion::Kind::kHeight, number(), {}};
  else if (key == "pitch")
    m = {Motion::Kind::kPitch, Deg2Rad(number()), {}};
  else if (key == "measure")
    m = {Motion::Kind::kMeasure, 0, {}};
  else if (key == "lost")
    m = {Motion::Kind::kLost, 0, {}};
  else if (key == "kidnap") {
    if (!v.IsSequence() || v.size() != 3)
      throw InputError(where + ".kidnap: expected [x, y, yaw_deg]");
    try {
      m = {Motion::Kind::kKidnap,
           0,
           {v[0].as<double>(), v[1].as<double>(), Deg2Rad(v[2].as<double>())}};
    } catch (const YAML::Exception&) {
      throw InputError(where + ".kidnap: '" + Fields::Dump(v) + "' is not three numbers");
    }
  } else {
    throw InputError(where + ": unknown motion '" + key + "'");
  }
  return m;
}

Scenario FromYaml(const YAML::Node& root, const std::string& file) {
  Scenario s = DefaultScenario();
  s.source = file;
  Fields f(root, file);
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  if (f.Has("world")) {
    f.Get("world", &s.world);
    if (s.world != "default" && std::filesystem::path(s.world).is_relative())
      s.world = (base / s.world).lexically_normal().string();
  }
  if (f.Has("seed")) {
    long long seed = 0;
    f.Get("seed", &seed);
    if (seed < 0) throw InputError(file + ".seed = " + std::to_string(seed) + " must be >= 0");
    s.seed = uint64_t(seed);
  }
  s.camera.noise.seed = s.seed;
  s.odometry.seed = s.seed;
  if (f.Has("camera")) {
    Fields c(f.Node("camera"), f.Sub("camera"));
    CameraIntrinsics& K = s.camera.intrinsics;
    c.Get("width", &K.width);
    c.Get("height", &K.height);
    c.Number("hfov_deg", &K.hfov, 1, 179, kPi / 180.0);
    c.Number("min_range", &K.min_range, 0, 1000);
    c.Number("max_range", &K.max_range, 0, 1000);
    if (c.Has("method")) {
      std::string m;
      c.Get("method", &m);
      s.camera.method = ParseCastMethod(m, c.Sub("method"));
    }
    c.Number("step", &s.camera.march_step, 1e-4, 1);
    c.Get("threads", &s.camera.threads);
  }
  if (f.Has("noise")) ReadNoise(f.Node("noise"), f.Sub("noise"), s.seed, &s.camera.noise);
  if (f.Has("odometry")) {
    const YAML::Node n = f.Node("odometry");
    if (n.IsScalar() && n.as<std::string>() == "none") {
      s.odometry = OdometryNoise{};
      s.odometry.seed = s.seed;
    } else {
      Fields o(n, f.Sub("odometry"));
      o.Number("distance_sigma", &s.odometry.distance_sigma, 0, 1);
      o.Number("turn_sigma_deg_per_rad", &s.odometry.turn_sigma, 0, 57, kPi / 180.0);
      o.Number("yaw_bias_deg_per_m", &s.odometry.yaw_bias_per_m, -28, 28, kPi / 180.0);
    }
  }
  if (f.Has("map")) {
    Fields m(f.Node("map"), f.Sub("map"));
    m.Number("cell_size", &s.map.cell_size, 1e-3, 10);
    m.Number("threshold", &s.map.threshold, 1e-4, 10);
    m.Get("weighted", &s.map.weighted);
    m.Get("merge_across_borders", &s.map.merge_across_borders);
    m.Get("remerge", &s.map.remerge);
    if (m.Has("near_filter")) {
      std::string v;
      m.Get("near_filter", &v);
      s.map.near_filter = ParseNearFilter(v, m.Sub("near_filter"));
    }
    if (m.Has("method")) {
      std::string v;
      m.Get("method", &v);
      s.map.method = ParseMapMethod(v, m.Sub("method"));
    }
    FusedMapOptions& fo = s.map.fused;
    m.Number("surfel_size", &fo.surfel_size, 0, 10);
    m.Number("gate_sigmas", &fo.gate_sigmas, 0, 100);
    m.Number("max_normal_angle_deg", &fo.max_normal_angle, 0, 180, kPi / 180.0);
    m.Number("max_incidence_deg", &fo.max_incidence, 0, 90, kPi / 180.0);
    m.Get("normal_stride", &fo.normal_stride);
    m.Get("confirm_frames", &fo.confirm_frames);
    m.Get("timeout_frames", &fo.timeout_frames);
    m.Get("keep_novel", &fo.keep_novel);
    m.Number("keep_max_sigma", &fo.keep_max_sigma, 0, 1);
    if (m.Has("sensor")) {
      Fields b(m.Node("sensor"), m.Sub("sensor"));
      fo.sensor_from_camera = false;
      b.Number("axial_a", &fo.sensor.axial_a, 0, 1);
      b.Number("axial_b", &fo.sensor.axial_b, 0, 1);
      b.Number("axial_c", &fo.sensor.axial_c, 0, 10);
      b.Number("lateral_px", &fo.sensor.lateral_px, 0, 10);
      b.Number("quant_coefficient", &fo.sensor.quant_coefficient, 0, 1);
      b.Number("min_sigma", &fo.sensor.min_sigma, 0, 1);
    }
  }
  if (f.Has("localization")) {
    Fields l(f.Node("localization"), f.Sub("localization"));
    if (l.Has("mode")) {
      std::string v;
      l.Get("mode", &v);
      s.localization.mode = ParseLocalizationMode(v, l.Sub("mode"));
    }
    if (l.Has("method")) {
      std::string v;
      l.Get("method", &v);
      if (v == "point2plane")
        s.localization.point_to_plane = true;
      else if (v == "point2point")
        s.localization.point_to_plane = false;
      else
        throw InputError(l.Sub("method") + " = '" + v + "' is not point2plane or point2point");
    }
    l.Get("frame_to_frame", &s.localization.frame_to_frame);
    l.Number("downsample", &s.localization.downsample, 0.005, 1);
    l.Number("map_voxel", &s.localization.map_voxel, 0.005, 1);
    l.Number("max_correspondence", &s.localization.max_correspondence, 0.01, 10);
    l.Number("max_range", &s.localization.max_range, 0.1, 1000);
    if (l.Has("rebuild_every")) {
      l.Get("rebuild_every", &s.localization.rebuild_every);
      if (s.localization.rebuild_every < 1 || s.localization.rebuild_every > 100000)
        throw InputError(l.Sub("rebuild_every") + " = " +
                         std::to_string(s.localization.rebuild_every) + " must be >= 1");
    }
    l.Number("min_fitness", &s.localization.min_fitness, 0, 1);
    l.Number("max_rmse", &s.localization.max_rmse, 0.001, 10);
    l.Number("rmse_noise_sigmas", &s.localization.rmse_noise_sigmas, 0, 100);
    l.Number("prior_sigma_translation", &s.localization.prior_sigma_translation, 1e-5, 100);
    l.Number("prior_sigma_rotation", &s.localization.prior_sigma_rotation, 1e-6, 10);
    l.Number("residual_sigma", &s.localization.residual_sigma, 1e-5, 1);
    l.Number("prior_effective_points", &s.localization.prior_effective_points, 0, 1e9);
    l.Get("motion_prior", &s.localization.motion_prior);
    l.Number("motion_distance_sigma", &s.localization.motion_distance_sigma, 0, 1);
    if (l.Has("motion_turn_sigma_deg_per_rad")) {
      double deg = 0.0;
      l.Number("motion_turn_sigma_deg_per_rad", &deg, 0, 57.3);
      s.localization.motion_turn_sigma = Deg2Rad(deg);
    }
    if (l.Has("motion_yaw_deg_per_m")) {
      double deg = 0.0;
      l.Number("motion_yaw_deg_per_m", &deg, 0, 28.6);
      s.localization.motion_yaw_per_m = Deg2Rad(deg);
    }
    l.Number("scan_information_share", &s.localization.scan_information_share, 1e-6, 1);
    l.Get("calibrate_yaw_drift", &s.localization.calibrate_yaw_drift);
    l.Number("yaw_drift_prior_m", &s.localization.yaw_drift_prior_m, 0.01, 1e6);
    l.Number("smooth_radius_deg", &s.localization.smooth_radius_deg, 0, 10);
    l.Number("smooth_tolerance_steps", &s.localization.smooth_tolerance_steps, 0, 100);
    l.Number("depth_quant_coefficient", &s.localization.depth_quant_coefficient, 0, 1);
    l.Get("pose_graph", &s.localization.pose_graph);
    l.Number("keyframe_distance", &s.localization.keyframe_distance, 0.01, 100);
    if (l.Has("keyframe_turn_deg")) {
      double deg = 0.0;
      l.Number("keyframe_turn_deg", &deg, 0.1, 180);
      s.localization.keyframe_turn = Deg2Rad(deg);
    }
    l.Number("loop_min_travel", &s.localization.loop_min_travel, 0.01, 1e6);
    l.Number("loop_radius", &s.localization.loop_radius, 0.01, 100);
    l.Number("rebuild_shift", &s.localization.rebuild_shift, 0, 100);
    l.Get("front_end_edges", &s.localization.front_end_edges);
    l.Get("planar", &s.localization.planar);
    l.Get("source_centroids", &s.localization.source_centroids);
    l.Get("project_to_surface", &s.localization.project_to_surface);
    l.Number("max_surface_variation", &s.localization.max_surface_variation, 0, 1);
    l.Number("crease_noise_factor", &s.localization.crease_noise_factor, 0, 100);
    l.Number("target_refresh_growth", &s.localization.target_refresh_growth, 1, 1000);
    if (l.Has("icp_target")) {
      std::string v;
      l.Get("icp_target", &v);
      if (v == "voxel")
        s.localization.icp_target_fused = false;
      else if (v == "fused")
        s.localization.icp_target_fused = true;
      else
        throw InputError(l.Sub("icp_target") + " = '" + v + "' is not voxel or fused");
    }
    if (l.Has("target_update_every")) {
      l.Get("target_update_every", &s.localization.target_update_every);
      if (s.localization.target_update_every < 1 || s.localization.target_update_every > 1000)
        throw InputError(l.Sub("target_update_every") + " = " +
                         std::to_string(s.localization.target_update_every) + " not in 1..1000");
    }
    if (l.Has("normal_neighbours")) {
      l.Get("normal_neighbours", &s.localization.normal_neighbours);
      if (s.localization.normal_neighbours < 3 || s.localization.normal_neighbours > 200)
        throw InputError(l.Sub("normal_neighbours") + " = " +
                         std::to_string(s.localization.normal_neighbours) + " not in 3..200");
    }
    if (l.Has("edge_margin_px")) {
      l.Get("edge_margin_px", &s.localization.edge_margin_px);
      if (s.localization.edge_margin_px < -1 || s.localization.edge_margin_px > 50)
        throw InputError(l.Sub("edge_margin_px") + " = " +
                         std::to_string(s.localization.edge_margin_px) + " not in -1..50");
    }
    if (l.Has("max_normal_angle_deg")) {
      double deg = 0.0;
      l.Number("max_normal_angle_deg", &deg, 0, 90);
      s.localization.max_normal_angle = Deg2Rad(deg);
    }
    l.Number("max_source_variation", &s.localization.max_source_variation, 0, 1);
    l.Number("degeneracy_threshold", &s.localization.degeneracy_threshold, 0, 1e12);
    l.Number("max_correction_sigmas", &s.localization.max_correction_sigmas, 0, 1e6);
    l.Number("correction_floor_m", &s.localization.correction_floor_m, 0, 100);
    if (l.Has("correction_floor_deg")) {
      double deg = 0.0;
      l.Number("correction_floor_deg", &deg, 0, 180);
      s.localization.correction_floor_rad = Deg2Rad(deg);
    }
    l.Get("gate_keeps_yaw", &s.localization.gate_keeps_yaw);
    l.Number("gate_yaw_agreement", &s.localization.gate_yaw_agreement, -1, 1);
    if (l.Has("gate_yaw_consistency_deg")) {
      double deg = 0.0;
      l.Number("gate_yaw_consistency_deg", &deg, 0, 180);
      s.localization.gate_yaw_consistency_rad = Deg2Rad(deg);
    }
    l.Get("gated_frames_in_target", &s.localization.gated_frames_in_target);
    l.Get("depth_weighting", &s.localization.depth_weighting);
    l.Number("depth_sigma_a", &s.localization.depth_sigma_a, 0, 1);
    l.Number("depth_sigma_b", &s.localization.depth_sigma_b, 0, 1);
    l.Number("depth_sigma_c", &s.localization.depth_sigma_c, 0, 10);
  }
  if (f.Has("robot")) {
    Fields r(f.Node("robot"), f.Sub("robot"));
    r.Number("radius", &s.robot_radius, 0.01, 5);
    if (r.Has("start")) {
      const YAML::Node st = r.Node("start");
      try {
        if (!st.IsSequence() || st.size() != 3) throw YAML::Exception({}, "");
        s.start = {st[0].as<double>(), st[1].as<double>(), Deg2Rad(st[2].as<double>())};
      } catch (const YAML::Exception&) {
        throw InputError(r.Sub("start") + ": '" + Fields::Dump(st) + "' is not [x, y, yaw_deg]");
      }
    }
    r.Number("sensor_height", &s.sensor_height, -100, 100);
    r.Number("sensor_pitch_deg", &s.sensor_pitch, -90, 90, kPi / 180.0);
    r.Number("max_step_distance", &s.max_step_distance, 1e-3, 100);
    r.Number("max_step_turn_deg", &s.max_step_turn, 0.01, 180, kPi / 180.0);
  }
  f.Number("steps_per_second", &s.steps_per_second, 0.1, 1000);
  if (f.Has("trajectory")) {
    const YAML::Node t = f.Node("trajectory");
    if (t.IsScalar() && t.as<std::string>() == "tour") {
      s.tour = true;
    } else if (t.IsSequence()) {
      s.tour = false;
      s.motions.clear();
      for (size_t i = 0; i < t.size(); ++i)
        s.motions.push_back(ReadMotion(t[i], f.Sub("trajectory") + "[" + std::to_string(i) + "]"));
    } else {
      throw InputError(f.Sub("trajectory") + ": expected 'tour' or a list of motions");
    }
  }
  if (!s.tour && !f.Has("robot")) {
    // A custom trajectory without a start would silently start at the tour's start.
  }
  s.Validate();
  return s;
}

}  // namespace

LocalizationMode ParseLocalizationMode(const std::string& text, const std::string& what) {
  if (text == "odometry" || text == "none") return LocalizationMode::kOdometry;
  if (text == "icp") return LocalizationMode::kIcp;
  if (text == "landmarks") return LocalizationMode::kLandmarks;
  if (text == "both") return LocalizationMode::kBoth;
  if (text == "external") return LocalizationMode::kExternal;
  throw InputError(what + " = '" + text + "' is not odometry, icp, landmarks, both or external");
}

const char* ToString(LocalizationMode m) {
  switch (m) {
    case LocalizationMode::kOdometry:
      return "odometry";
    case LocalizationMode::kIcp:
      return "icp";
    case LocalizationMode::kLandmarks:
      return "landmarks";
    case LocalizationMode::kBoth:
      return "both";
    case LocalizationMode::kExternal:
      return "external";
  }
  return "?";
}

void Scenario::Validate() const {
  camera.Validate(source + ".camera");
  odometry.Validate(source + ".odometry");
  map.Validate(source + ".map");
  if (!(robot_radius > 0)) throw InputError(source + ".robot.radius must be > 0");
  const std::string l = source + ".localization.";
  if (!(localization.rmse_noise_sigmas >= 0.0 && localization.rmse_noise_sigmas <= 100.0))
    throw InputError(l + "rmse_noise_sigmas = " + std::to_string(localization.rmse_noise_sigmas) +
                     " not in [0, 100]");
  if (!(localization.max_normal_angle >= 0.0 && localization.max_normal_angle <= kPi / 2 + 1e-12))
    throw InputError(l + "max_normal_angle_deg = " +
                     std::to_string(Rad2Deg(localization.max_normal_angle)) + " not in [0, 90]");
  if (!(localization.max_source_variation >= 0.0 && localization.max_source_variation <= 1.0))
    throw InputError(l + "max_source_variation = " +
                     std::to_string(localization.max_source_variation) + " not in [0, 1]");
  if (localization.icp_target_fused && map.method != MapMethod::kFused)
    throw InputError(l + "icp_target = fused needs map.method fused (it is '" +
                     ToString(map.method) + "')");
  if (localization.depth_weighting && !(localization.depth_sigma_a > 0))
    throw InputError(source +
                     ".localization.depth_sigma_a = " + std::to_string(localization.depth_sigma_a) +
                     " must be > 0 when depth_weighting is on");
}

PointMapOptions ResolvedMapOptions(const Scenario& s) {
  PointMapOptions o = s.map;
  o.fused.threads = s.camera.threads;  // the scenario's thread count (0 = all cores)
  if (!o.fused.sensor_from_camera) return o;
  const SensorNoise& n = s.camera.noise;
  SensorBelief& b = o.fused.sensor;
  b.axial_a = n.axial ? n.axial_a : 0.0;
  b.axial_b = n.axial ? n.axial_b : 0.0;
  b.axial_c = n.axial ? n.axial_c : 0.0;
  b.lateral_px = n.lateral ? n.lateral_sigma_px : 0.0;
  b.quant_coefficient = n.quantize ? n.quant_coefficient : 0.0;
  if (n.quantize && n.quant_coefficient == 0.0)
    b.min_sigma = std::max(b.min_sigma, n.quant_step / std::sqrt(12.0));
  return o;
}

Scenario DefaultScenario() {
  Scenario s;
  s.seed = 1;
  s.camera.intrinsics.width = 320;
  s.camera.intrinsics.height = 240;
  s.camera.intrinsics.hfov = Deg2Rad(60.0);
  // A Kinect-class sensor's working range (the noise model is fitted from 0.4 m on).
  s.camera.intrinsics.min_range = 0.4;
  s.camera.intrinsics.max_range = 8.0;
  s.camera.noise = SensorNoise::Kinect(s.seed);
  s.odometry = OdometryNoise::Default(s.seed);
  s.map.method = MapMethod::kFused;
  s.start = DefaultTourStart();
  s.tour = true;
  return s;
}

namespace {
Scenario FromRoot(const YAML::Node& root, const std::string& source) {
  if (root.IsNull()) {
    Scenario s = DefaultScenario();
    s.source = source;
    return s;
  }
  return FromYaml(root, source);
}
}  // namespace

Scenario LoadScenario(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open scenario file");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML error: " + e.msg);
  }
  return FromRoot(root, path);
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML error: " + e.msg);
  }
  return FromRoot(root, source);
}

std::string ScenarioToYaml(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(10);
  e << YAML::BeginMap;
  // yaml-cpp writes a path with control characters or outer spaces as a plain scalar, which
  // reads back without them (found by fuzz_scenario): such a path is written double-quoted.
  const bool plain = !s.world.empty() && s.world.front() != ' ' && s.world.back() != ' ' &&
                     std::none_of(s.world.begin(), s.world.end(),
                                  [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  e << YAML::Key << "world" << YAML::Value;
  if (!plain) e << YAML::DoubleQuoted;
  e << s.world;
  e << YAML::Key << "seed" << YAML::Value << s.seed;
  const CameraIntrinsics& K = s.camera.intrinsics;
  e << YAML::Key << "camera" << YAML::Value << YAML::BeginMap << YAML::Key << "width" << YAML::Value
    << K.width << YAML::Key << "height" << YAML::Value << K.height << YAML::Key << "hfov_deg"
    << YAML::Value << Rad2Deg(K.hfov) << YAML::Key << "min_range" << YAML::Value << K.min_range
    << YAML::Key << "max_range" << YAML::Value << K.max_range << YAML::Key << "method"
    << YAML::Value << ToString(s.camera.method) << YAML::Key << "step" << YAML::Value
    << s.camera.march_step << YAML::Key << "threads" << YAML::Value << s.camera.threads
    << YAML::EndMap;
  const SensorNoise& n = s.camera.noise;
  e << YAML::Key << "noise" << YAML::Value << YAML::BeginMap << YAML::Key << "axial" << YAML::Value
    << n.axial << YAML::Key << "axial_a" << YAML::Value << n.axial_a << YAML::Key << "axial_b"
    << YAML::Value << n.axial_b << YAML::Key << "axial_c" << YAML::Value << n.axial_c << YAML::Key
    << "lateral" << YAML::Value << n.lateral << YAML::Key << "lateral_sigma_px" << YAML::Value
    << n.lateral_sigma_px << YAML::Key << "quantize" << YAML::Value << n.quantize << YAML::Key
    << "quant_coefficient" << YAML::Value << n.quant_coefficient << YAML::Key << "quant_step"
    << YAML::Value << n.quant_step << YAML::Key << "dropout" << YAML::Value << n.dropout
    << YAML::Key << "dropout_probability" << YAML::Value << n.dropout_probability << YAML::Key
    << "edges" << YAML::Value << n.edges << YAML::Key << "edge_threshold" << YAML::Value
    << n.edge_threshold << YAML::Key << "edge_missing_probability" << YAML::Value
    << n.edge_missing_probability << YAML::EndMap;
  e << YAML::Key << "odometry" << YAML::Value << YAML::BeginMap << YAML::Key << "distance_sigma"
    << YAML::Value << s.odometry.distance_sigma << YAML::Key << "turn_sigma_deg_per_rad"
    << YAML::Value << Rad2Deg(s.odometry.turn_sigma) << YAML::Key << "yaw_bias_deg_per_m"
    << YAML::Value << Rad2Deg(s.odometry.yaw_bias_per_m) << YAML::EndMap;
  e << YAML::Key << "map" << YAML::Value << YAML::BeginMap << YAML::Key << "cell_size"
    << YAML::Value << s.map.cell_size << YAML::Key << "threshold" << YAML::Value << s.map.threshold
    << YAML::Key << "weighted" << YAML::Value << s.map.weighted << YAML::Key
    << "merge_across_borders" << YAML::Value << s.map.merge_across_borders << YAML::Key << "remerge"
    << YAML::Value << s.map.remerge << YAML::Key << "near_filter" << YAML::Value
    << ToString(s.map.near_filter) << YAML::Key << "method" << YAML::Value << ToString(s.map.method)
    << YAML::Key << "surfel_size" << YAML::Value << s.map.fused.surfel_size << YAML::Key
    << "gate_sigmas" << YAML::Value << s.map.fused.gate_sigmas << YAML::Key
    << "max_normal_angle_deg" << YAML::Value << Rad2Deg(s.map.fused.max_normal_angle) << YAML::Key
    << "max_incidence_deg" << YAML::Value << Rad2Deg(s.map.fused.max_incidence) << YAML::Key
    << "normal_stride" << YAML::Value << s.map.fused.normal_stride << YAML::Key << "confirm_frames"
    << YAML::Value << s.map.fused.confirm_frames << YAML::Key << "timeout_frames" << YAML::Value
    << s.map.fused.timeout_frames;
  e << YAML::Key << "keep_novel" << YAML::Value << s.map.fused.keep_novel << YAML::Key
    << "keep_max_sigma" << YAML::Value << s.map.fused.keep_max_sigma;
  if (!s.map.fused.sensor_from_camera) {
    const SensorBelief& b = s.map.fused.sensor;
    e << YAML::Key << "sensor" << YAML::Value << YAML::BeginMap << YAML::Key << "axial_a"
      << YAML::Value << b.axial_a << YAML::Key << "axial_b" << YAML::Value << b.axial_b << YAML::Key
      << "axial_c" << YAML::Value << b.axial_c << YAML::Key << "lateral_px" << YAML::Value
      << b.lateral_px << YAML::Key << "quant_coefficient" << YAML::Value << b.quant_coefficient
      << YAML::Key << "min_sigma" << YAML::Value << b.min_sigma << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "localization" << YAML::Value << YAML::BeginMap << YAML::Key << "mode"
    << YAML::Value << ToString(s.localization.mode) << YAML::Key << "method" << YAML::Value
    << (s.localization.point_to_plane ? "point2plane" : "point2point") << YAML::Key
    << "frame_to_frame" << YAML::Value << s.localization.frame_to_frame << YAML::Key << "downsample"
    << YAML::Value << s.localization.downsample << YAML::Key << "map_voxel" << YAML::Value
    << s.localization.map_voxel << YAML::Key << "max_correspondence" << YAML::Value
    << s.localization.max_correspondence << YAML::Key << "max_range" << YAML::Value
    << s.localization.max_range << YAML::Key << "rebuild_every" << YAML::Value
    << s.localization.rebuild_every << YAML::Key << "min_fitness" << YAML::Value
    << s.localization.min_fitness << YAML::Key << "max_rmse" << YAML::Value
    << s.localization.max_rmse << YAML::Key << "rmse_noise_sigmas" << YAML::Value
    << s.localization.rmse_noise_sigmas << YAML::Key << "prior_sigma_translation" << YAML::Value
    << s.localization.prior_sigma_translation << YAML::Key << "prior_sigma_rotation" << YAML::Value
    << s.localization.prior_sigma_rotation << YAML::Key << "residual_sigma" << YAML::Value
    << s.localization.residual_sigma << YAML::Key << "prior_effective_points" << YAML::Value
    << s.localization.prior_effective_points << YAML::Key << "motion_prior" << YAML::Value
    << s.localization.motion_prior << YAML::Key << "motion_distance_sigma" << YAML::Value
    << s.localization.motion_distance_sigma << YAML::Key << "motion_turn_sigma_deg_per_rad"
    << YAML::Value << Rad2Deg(s.localization.motion_turn_sigma) << YAML::Key
    << "motion_yaw_deg_per_m" << YAML::Value << Rad2Deg(s.localization.motion_yaw_per_m)
    << YAML::Key << "scan_information_share" << YAML::Value << s.localization.scan_information_share
    << YAML::Key << "calibrate_yaw_drift" << YAML::Value << s.localization.calibrate_yaw_drift
    << YAML::Key << "yaw_drift_prior_m" << YAML::Value << s.localization.yaw_drift_prior_m
    << YAML::Key << "smooth_radius_deg" << YAML::Value << s.localization.smooth_radius_deg
    << YAML::Key << "smooth_tolerance_steps" << YAML::Value << s.localization.smooth_tolerance_steps
    << YAML::Key << "depth_quant_coefficient" << YAML::Value
    << s.localization.depth_quant_coefficient << YAML::Key << "pose_graph" << YAML::Value
    << s.localization.pose_graph << YAML::Key << "keyframe_distance" << YAML::Value
    << s.localization.keyframe_distance << YAML::Key << "keyframe_turn_deg" << YAML::Value
    << Rad2Deg(s.localization.keyframe_turn) << YAML::Key << "loop_min_travel" << YAML::Value
    << s.localization.loop_min_travel << YAML::Key << "loop_radius" << YAML::Value
    << s.localization.loop_radius << YAML::Key << "rebuild_shift" << YAML::Value
    << s.localization.rebuild_shift << YAML::Key << "front_end_edges" << YAML::Value
    << s.localization.front_end_edges << YAML::Key << "planar" << YAML::Value
    << s.localization.planar << YAML::Key << "source_centroids" << YAML::Value
    << s.localization.source_centroids << YAML::Key << "project_to_surface" << YAML::Value
    << s.localization.project_to_surface << YAML::Key << "max_surface_variation" << YAML::Value
    << s.localization.max_surface_variation << YAML::Key << "crease_noise_factor" << YAML::Value
    << s.localization.crease_noise_factor << YAML::Key << "target_refresh_growth" << YAML::Value
    << s.localization.target_refresh_growth << YAML::Key << "normal_neighbours" << YAML::Value
    << s.localization.normal_neighbours << YAML::Key << "edge_margin_px" << YAML::Value
    << s.localization.edge_margin_px << YAML::Key << "max_normal_angle_deg" << YAML::Value
    << Rad2Deg(s.localization.max_normal_angle) << YAML::Key << "max_source_variation"
    << YAML::Value << s.localization.max_source_variation << YAML::Key << "degeneracy_threshold"
    << YAML::Value << s.localization.degeneracy_threshold << YAML::Key << "max_correction_sigmas"
    << YAML::Value << s.localization.max_correction_sigmas << YAML::Key << "correction_floor_m"
    << YAML::Value << s.localization.correction_floor_m << YAML::Key << "correction_floor_deg"
    << YAML::Value << Rad2Deg(s.localization.correction_floor_rad) << YAML::Key << "gate_keeps_yaw"
    << YAML::Value << s.localization.gate_keeps_yaw << YAML::Key << "gate_yaw_agreement"
    << YAML::Value << s.localization.gate_yaw_agreement << YAML::Key << "gate_yaw_consistency_deg"
    << YAML::Value << Rad2Deg(s.localization.gate_yaw_consistency_rad) << YAML::Key
    << "gated_frames_in_target" << YAML::Value << s.localization.gated_frames_in_target << YAML::Key
    << "depth_weighting" << YAML::Value << s.localization.depth_weighting << YAML::Key
    << "depth_sigma_a" << YAML::Value << s.localization.depth_sigma_a << YAML::Key
    << "depth_sigma_b" << YAML::Value << s.localization.depth_sigma_b << YAML::Key
    << "depth_sigma_c" << YAML::Value << s.localization.depth_sigma_c;
  e << YAML::Key << "target_update_every" << YAML::Value << s.localization.target_update_every
    << YAML::Key << "icp_target" << YAML::Value
    << (s.localization.icp_target_fused ? "fused" : "voxel") << YAML::EndMap;
  e << YAML::Key << "robot" << YAML::Value << YAML::BeginMap << YAML::Key << "radius" << YAML::Value
    << s.robot_radius << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginSeq
    << s.start.x << s.start.y << Rad2Deg(s.start.yaw) << YAML::EndSeq << YAML::Key
    << "sensor_height" << YAML::Value << s.sensor_height << YAML::Key << "sensor_pitch_deg"
    << YAML::Value << Rad2Deg(s.sensor_pitch) << YAML::Key << "max_step_distance" << YAML::Value
    << s.max_step_distance << YAML::Key << "max_step_turn_deg" << YAML::Value
    << Rad2Deg(s.max_step_turn) << YAML::EndMap;
  e << YAML::Key << "steps_per_second" << YAML::Value << s.steps_per_second;
  e << YAML::Key << "trajectory" << YAML::Value;
  if (s.tour) {
    e << "tour";
  } else {
    e << YAML::BeginSeq;
    for (const Motion& m : s.motions) {
      e << YAML::Flow << YAML::BeginMap;
      switch (m.kind) {
        case Motion::Kind::kDrive:
          e << YAML::Key << "drive" << YAML::Value << m.value;
          break;
        case Motion::Kind::kTurn:
          e << YAML::Key << "turn" << YAML::Value << Rad2Deg(m.value);
          break;
        case Motion::Kind::kHeight:
          e << YAML::Key << "height" << YAML::Value << m.value;
          break;
        case Motion::Kind::kPitch:
          e << YAML::Key << "pitch" << YAML::Value << Rad2Deg(m.value);
          break;
        case Motion::Kind::kMeasure:
          e << YAML::Key << "measure" << YAML::Value << true;
          break;
        case Motion::Kind::kLost:
          e << YAML::Key << "lost" << YAML::Value << true;
          break;
        case Motion::Kind::kKidnap:
          e << YAML::Key << "kidnap" << YAML::Value << YAML::Flow << YAML::BeginSeq << m.target.x
            << m.target.y << Rad2Deg(m.target.yaw) << YAML::EndSeq;
          break;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

void SaveScenario(const Scenario& s, const std::string& path) {
  WriteFileAtomically(path, ScenarioToYaml(s));
}

}  // namespace ceilsim
