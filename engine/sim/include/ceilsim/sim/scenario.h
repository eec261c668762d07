#pragma once
// A scenario: the world, the camera and its noise, odometry noise, map and localization
// settings, the robot's start and the motions to run. Loaded from and saved to YAML
// (docs/scenario.md). Every field has a default; the default scenario is the built-in world and
// tour with the settings docs/localization.md names (Kinect noise, 5 % odometry noise).
#include <cstdint>
#include <string>
#include <vector>

#include "ceilsim/mapping/point_map_options.h"
#include "ceilsim/robot/odometry.h"
#include "ceilsim/robot/robot.h"
#include "ceilsim/sensor/range_camera.h"

namespace ceilsim {

struct Motion {
  enum class Kind { kDrive, kTurn, kHeight, kPitch, kMeasure, kKidnap, kLost };
  Kind kind = Kind::kMeasure;
  double value = 0.0;  // metres (drive, height) or radians (turn, pitch)
  PlanarPose target;   // kKidnap: the new true pose
};

// kExternal: the robot does not localize itself; its estimate comes from outside
// (Simulation::SetEstimate, e.g. the user's own SLAM from Python) and builds the map.
enum class LocalizationMode { kOdometry, kIcp, kLandmarks, kBoth, kExternal };
LocalizationMode ParseLocalizationMode(const std::string& text, const std::string& what);
const char* ToString(LocalizationMode m);

// The map's settings are the mapping module's own options struct.
using MapSettings = PointMapOptions;
using NearFilterMode = NearFilter;

struct LocalizationSettings {
  LocalizationMode mode = LocalizationMode::kIcp;
  bool point_to_plane = true;
  bool frame_to_frame = false;
  double downsample = 0.05;         // m, voxel size of the scan (source)
  double map_voxel = 0.03;          // m, voxel size of the map points used as the ICP target
  double max_correspondence = 0.1;  // m
  double max_range = 5.0;           // m: only points this near register and build the target
                                    // (the Kinect model's axial sigma is < 4.2 cm there; 4 m
                                    // measured worse on the tour: far walls fix the pose)
  int rebuild_every = 10;           // no effect since the target is incremental (kept: old files)
  double min_fitness = 0.3;         // below it a registration is refused
  double max_rmse = 0.05;           // m, above it a registration is refused...
  // ...widened by the scan's own noise: the limit is sqrt(max_rmse^2 + (k sigma)^2) with sigma
  // the RMS of the sensor model's sigma(z) over the scan's points (far points scatter more);
  // 0 = max_rmse alone.
  double rmse_noise_sigmas = 3.0;
  // Odometry prior in the ICP objective (docs/localization.md): how far one step's prediction
  // may be off, against the point residuals' sigma. It keeps ICP from sliding along directions
  // a scan does not constrain (a flat wall seen alone).
  double prior_sigma_translation = 0.01;  // m
  double prior_sigma_rotation = 0.005;    // rad
  double residual_sigma = 0.01;           // m
  // The scan's weight against the prior, in points; 0 = the prior weighs as one point (best
  // measured on the default tour: ATE 0.18 m against 0.43 m with 50 and 0.49 m with 10).
  double prior_effective_points = 0;
  // Motion prior from a propagated covariance (docs/localization.md "Motion prior"): the
  // estimate's uncertainty in x, y, yaw grows each step by the robot's belief of its odometry
  // noise (below) and shrinks by the scan's information; ICP weighs the odometry prediction by
  // its inverse. A well-registered robot then resists a sudden slide, a robot whose scans left
  // a direction unconstrained accepts the correction when structure comes into view.
  // false: the fixed per-step prior above (prior_sigma_*, prior_effective_points).
  bool motion_prior = true;
  double motion_distance_sigma = 0.05;             // per metre driven
  double motion_turn_sigma = 0.03490658503988659;  // rad per rad turned (2 deg/rad)
  double motion_yaw_per_m = 0.008726646259971648;  // rad per metre driven (0.5 deg/m)
  // The share of the scan's points counted as independent measurements (map and scan share
  // systematic errors, so their residuals are not independent).
  double scan_information_share = 0.3;
  // The robot learns its odometry's yaw drift per metre from the yaw corrections ICP makes on
  // straight drives (their mean per metre, shrunk towards 0 by yaw_drift_prior_m metres of
  // evidence) and removes it from each prediction: a systematic bias the registration only
  // partly corrects frame by frame would otherwise leak into the map.
  bool calibrate_yaw_drift = true;
  double yaw_drift_prior_m = 2.0;
  // Pose graph back end (localization::KeyframeGraph, docs/localization.md "Pose graph and
  // loop closure"): keyframes every keyframe_distance m or keyframe_turn rad, loop closures
  // against the keyframes left more than loop_min_travel m of path ago within loop_radius m;
  // after an optimization that moves a keyframe more than rebuild_shift m, the ICP target is
  // rebuilt from every frame at its corrected pose.
  bool pose_graph = false;         // measured worse on the default tour (docs/localization.md)
  double keyframe_distance = 0.3;  // m
  double keyframe_turn = 0.1745329251994330;  // rad (10 deg)
  double loop_min_travel = 4.0;               // m
  double loop_radius = 2.5;                   // m
  double rebuild_shift = 0.005;               // m
  // Chain edges between keyframes from the front end's own motion (true) or from local
  // submap registrations (false); localization::KeyframeGraphOptions::front_end_edges.
  bool front_end_edges = true;
  bool planar = true;  // sensor height and tilt are known: register x, y, yaw only
  // The scan is downsampled to voxel centroids (true) or to the first point of each voxel.
  bool source_centroids = true;
  int normal_neighbours = 20;  // k of the target's PCA normals
  // Target points move onto their neighbourhood's plane (localization::TargetIndexOptions).
  bool project_to_surface = true;
  // Target points on creases and corners get no plane (TargetIndexOptions); 0 = off.
  double max_surface_variation = 0.1;
  // The crease test's allowance for noise: each target point's expected variance is this
  // times the sensor model's sigma(z)^2 at the depths it was seen from (below); 0 = none.
  double crease_noise_factor = 1.0;
  // The ICP target is kept up incrementally (localization::VoxelTarget): a voxel's plane (normal,
  // crease test, projection) is estimated again when its observed points have grown by this
  // factor since the last estimate; 1 = every frame that sees it.
  double target_refresh_growth = 2.0;
  // Map voxels seen before take new observations into the ICP target only every this many
  // frames (new voxels at once): the scan registers against a map whose old parts lag the last
  // few frames and their pose errors (measured: tour ATE 0.0117 m at 1, 0.0106 m at 10, seed 1;
  // docs/localization.md "Target update lag"). 1 = every frame.
  int target_update_every = 10;
  // What scan-to-map ICP aligns to: the incremental voxel target (false, the default) or the
  // fused map's confirmed surfels near the robot (true: `icp_target: fused`, needs map.method
  // fused; measured worse on the tour and rebuilt from the whole map each frame, so slow;
  // docs/localization.md "ICP against the fused map").
  bool icp_target_fused = false;
  // Range smoothing before registration and its target (an edge-aware box filter of radius
  // smooth_radius_deg in pixels of the camera, rows then columns): the sensor's disparity
  // quantisation lays sloping surfaces out as terraces of constant depth that move with the camera,
  // and ICP locks onto them. Neighbours count when within smooth_tolerance_steps quantisation steps
  // depth_quant_coefficient * r^2 (the robot's belief of its sensor) plus 3 sigma(z).
  double smooth_radius_deg = 0.65;  // the box half-width as an angle: 3 px at 320 px / 60 deg,
                                    // 2 px at 160 px (rounded); 0 = off
  double smooth_tolerance_steps = 1.5;
  double depth_quant_coefficient = 0.00285;  // 1/m (Kinect v1: 1/8 px of disparity)
  // Pixels within this many pixels of a depth discontinuity are left out of registration and
  // of its target (edge artefacts); -1 = keep every pixel.
  int edge_margin_px = 2;
  // Normal compatibility (localization::RegistrationOptions::max_normal_angle): a scan voxel's
  // normal (PCA of its points) and its partner's may differ by at most this; 0 = no check.
  double max_normal_angle = 0.5235987755982988;  // rad (30 deg)
  // Scan voxels that are not a plane (a crease, a corner: their centroid lies off every
  // surface) are left out when their surface variation, less the sensor model's noise
  // allowance, exceeds this; 0 = keep all.
  double max_source_variation = 0.0;
  // Directions whose information from the scan is below this stay at the odometry prediction
  // (localization::RegistrationOptions::degeneracy_threshold); 0 = off.
  double degeneracy_threshold = 5.0;
  // Odometry gate (docs/navigation.md "Registration against odometry"): a registration that
  // moves the position from the odometry prediction by more than max_correction_sigmas times
  // the motion prior's sigma (Mahalanobis over its x, y marginal) AND by more than
  // correction_floor_m, or the yaw by more than that many of its sigma AND by more than
  // correction_floor_rad, is refused (the robot keeps odometry, and its covariance grows, so a
  // real correction is taken once the odometry's own uncertainty allows it). A scan that slides
  // along a corridor against a 0.1 m drive does so by 4-26 cm in one step. Needs
  // motion_prior; 0 = off.
  double max_correction_sigmas = 0.0;
  double correction_floor_m = 0.015;                   // m: corrections this small always pass
  double correction_floor_rad = 0.017453292519943295;  // rad (1 deg)
  // What the gate does with a registration it refuses for its position (docs/navigation.md,
  // "The gate and the yaw"): false = the robot keeps odometry whole; true = the scan is
  // registered again with the position held at the prediction, and that registration's yaw is
  // taken when the guard accepts it (the position stays odometry's). A turn's own yaw error
  // (2 deg/rad) otherwise stays whenever the scan that would correct it also moves the
  // position by more than the gate allows.
  bool gate_keeps_yaw = false;
  // ...and only when, turned to that yaw, this much more of the scan (a share of its points)
  // lies within 3 residual_sigma of the map than at the prediction.
  double gate_yaw_agreement = 0.02;
  // ...and only when it is within this of the refused registration's own yaw correction, and
  // that registration had no degenerate direction.
  double gate_yaw_consistency_rad = 0.017453292519943295;  // rad (1 deg)
  // Frames whose position the gate refused go into the ICP target too (true) or not (false:
  // their position is odometry's, which the scan contradicted).
  bool gated_frames_in_target = true;
  // Each source point and map observation weighs as its inverse depth variance from the
  // robot's belief of its sensor, sigma(z) = a + b (z - c)^2 (the Kinect v1 figures by
  // default), relative to residual_sigma; false: every point weighs 1.
  bool depth_weighting = true;
  double depth_sigma_a = 0.0012;  // m
  double depth_sigma_b = 0.0019;  // 1/m
  double depth_sigma_c = 0.4;     // m
};

struct Scenario {
  std::string world = "default";  // "default" or a world YAML path
  std::string source = "<default>";
  uint64_t seed = 1;
  CameraOptions camera;
  OdometryNoise odometry;
  MapSettings map;
  LocalizationSettings localization;
  double robot_radius = 0.2;       // m
  PlanarPose start;                // true start = the robot's initial belief
  double sensor_height = 0.6;      // m above z = 0
  double sensor_pitch = 0.0;       // rad
  double max_step_distance = 0.1;  // m: longer drives are split, one measurement per part
  double max_step_turn = 0.1745329251994330;  // rad (10 deg)
  double steps_per_second = 10.0;             // for the UI's play mode and TUM timestamps
  bool tour = true;                           // run the built-in tour of the default world
  std::vector<Motion> motions;                // used when tour is false

  void Validate() const;
};

// The built-in default scenario: default world, tour, 320x240 at 60 deg, Kinect noise,
// odometry noise OdometryNoise::Default, ICP localization, the fused map.
Scenario DefaultScenario();
// The map's options as the simulation builds the map with them: with
// map.fused.sensor_from_camera, the fused map's sensor belief is the camera's noise model (the
// stages that are off count 0; min_sigma stays, raised to a fixed quantisation step / sqrt 12).
PointMapOptions ResolvedMapOptions(const Scenario& s);
// The default world's tour (>= 30 m, every room), as motions of at most the given sizes.
std::vector<Motion> DefaultTour(const Scenario& s);
// Start pose of the default tour.
PlanarPose DefaultTourStart();

Scenario LoadScenario(const std::string& path);
// Scenario YAML given as text (a sweep's generated scenario, Python's dict). `source` names it
// in every error and is the path that relative world paths resolve against (its folder).
Scenario ParseScenario(const std::string& yaml_text, const std::string& source);
void SaveScenario(const Scenario& s, const std::string& path);
std::string ScenarioToYaml(const Scenario& s);

// Splits a motion list so that no drive exceeds max_step_distance and no turn max_step_turn.
std::vector<Motion> SplitMotions(const std::vector<Motion>& motions, double max_distance,
                                 double max_turn);

}  // namespace ceilsim
