#pragma once
// The robot's localization in the loop: scan-to-map ICP (or frame-to-frame) from the
// odometry-predicted pose, with a guard that refuses collapsed registrations. Uses only the
// robot's own data: body-frame points, its predicted pose and the points it has mapped.
#include <Eigen/Geometry>
#include <memory>
#include <unordered_map>
#include <vector>

#include "ceilsim/core/cell_hash_table.h"
#include "ceilsim/core/unit_ray_table.h"
#include "ceilsim/landmarks/landmark.h"
#include "ceilsim/landmarks/landmark_detector.h"
#include "ceilsim/localization/frame_to_frame.h"
#include "ceilsim/localization/keyframe_graph.h"
#include "ceilsim/localization/motion_prior.h"
#include "ceilsim/localization/range_smoothing.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/target_index.h"
#include "ceilsim/localization/voxel_target.h"
#include "ceilsim/mapping/surfel_map.h"
#include "ceilsim/sim/scenario.h"
#include "ceilsim/sim/simulation.h"
#include "surfel_target.h"

namespace ceilsim {

class Localizer {
 public:
  explicit Localizer(const LocalizationSettings& settings);

  // Returns the corrected T(world <- body) in *pose (unchanged when refused or not attempted).
  LocalizationReport Correct(const std::vector<Eigen::Vector3d>& body_points,
                             Eigen::Isometry3d* pose);
  // Landmark odometry: detects landmarks in `m`, associates them with the previous frame's by
  // the predicted motion and, when a rigid fit over >= 2 corners agrees, corrects *pose.
  LocalizationReport CorrectWithLandmarks(const Measurement& m, Eigen::Isometry3d* pose);
  // Landmarks detected in the current frame (body frame), for the UI and for scoring.
  const std::vector<Landmark>& landmarks() const { return current_landmarks_; }
  // Detects without correcting (for scoring when the mode does not use landmarks).
  void DetectOnly(const Measurement& m, const Eigen::Isometry3d& pose);
  // What DetectOnly detects, without the localizer: any thread may call it (the same
  // landmarks for any thread count).
  static std::vector<Landmark> Detect(const Measurement& m, const Eigen::Isometry3d& pose,
                                      int threads);
  // Ends the frame: the final pose becomes the reference of the next landmark step.
  void EndFrame(const Eigen::Isometry3d& final_pose);
  // Adds a frame inserted into the map with pose T to the registration target.
  void AddToMap(const std::vector<Eigen::Vector3d>& body_points, const Eigen::Isometry3d& T);
  size_t target_size() const { return target_.size(); }
  // ICP against the fused map's surfels (localization.icp_target: fused) instead of the voxel
  // target: `map` must outlive the localizer; nullptr = the voxel target.
  void SetFusedMap(const SurfelMap* map) { fused_map_ = map; }
  // The pose graph back end (settings.pose_graph, ICP modes): offers the frame whose
  // registration points these are, at the front end's final pose. When the graph was
  // optimized the caller moves its estimate to the step's pose; when a keyframe moved more
  // than rebuild_shift the ICP target is rebuilt from every stored frame at its new pose.
  // Call before AddToMap of the same frame, for every frame that AddToMap gets.
  localization::KeyframeStep BackEnd(const std::vector<Eigen::Vector3d>& body_points,
                                     const Eigen::Isometry3d& pose);
  bool has_pose_graph() const { return graph_ != nullptr; }
  const localization::KeyframeGraph* pose_graph() const { return graph_.get(); }
  // The next keyframe starts a new chain (the estimate jumped: relocalized, reset).
  void BreakChain() {
    if (graph_) graph_->BreakChain();
  }
  // The measurement's body-frame points that ICP and its target use: every valid pixel but
  // those within edge_margin_px of a depth discontinuity (none in modes without ICP).
  std::vector<Eigen::Vector3d> RegistrationPoints(const Measurement& m) const;

 private:
  LocalizationSettings settings_;
  // The target: the centroid of every map voxel (side map_voxel) of the frames inserted so
  // far, kept up incrementally. Averaging many observations puts the centroid on the surface
  // despite sensor noise.
  localization::VoxelTarget target_;
  const SurfelMap* fused_map_ = nullptr;
  SurfelTarget surfel_target_;
  double DepthSigma(double depth) const;  // sigma(z) of the robot's sensor model, m
  localization::RangeSmoothingOptions SmoothingOptions(double focal_px) const;
  localization::MotionNoiseBelief MotionBelief() const;  // the robot's belief of its odometry
  // The guard's inlier RMSE limit for this scan: max_rmse widened by its points' noise.
  double RmseLimit(const std::vector<Eigen::Vector3d>& source) const;
  // Inverse depth variance of a point at `depth` (body x) against residual_sigma (1 when
  // depth_weighting is off).
  double DepthWeight(double depth) const;
  // The scan within max_range, downsampled to one point per voxel, with its weights.
  // With `normals`, also each voxel's PCA normal (zero when its points do not fix one) for the
  // normal compatibility check; voxels failing max_source_variation are left out.
  void PrepareSource(const std::vector<Eigen::Vector3d>& body_points,
                     std::vector<Eigen::Vector3d>* source, std::vector<double>* weights,
                     std::vector<Eigen::Vector3d>* normals = nullptr) const;
  // Scratch of PrepareSource and AddToMap (voxel key -> index in first-seen order), reused.
  mutable CellHashTable scratch_slots_;
  std::vector<uint64_t> scratch_keys_;                 // AddToMap's per-point voxel keys
  mutable std::vector<uint64_t> scratch_source_keys_;  // PrepareSource's voxel keys
  // The camera's unit rays per pixel (RegistrationPoints).
  mutable UnitRayTable rays_;
  std::unique_ptr<localization::FrameToFrame> f2f_;
  std::unique_ptr<localization::KeyframeGraph> graph_;
  // The odometry prediction of the current frame (yaw drift removed), for the graph.
  Eigen::Isometry3d last_prediction_ = Eigen::Isometry3d::Identity();
  bool has_prediction_ = false;
  // Each mapped frame's map-voxel averages (body frame, point count), for rebuilding the
  // target at corrected poses; frame i here is frame i of the graph.
  struct FrameCells {
    std::vector<Eigen::Vector3d> centroids;
    std::vector<int> counts;
  };
  std::vector<FrameCells> stored_frames_;
  bool rebuild_pending_ = false;
  // Adds a frame's cells at pose T (voxel keys given, or where each centroid falls).
  void Accumulate(const FrameCells& cells, const Eigen::Isometry3d& T,
                  const std::vector<uint64_t>* keys = nullptr);
  void RebuildTarget();
  Eigen::Isometry3d previous_pose_ = Eigen::Isometry3d::Identity();
  std::vector<Landmark> previous_landmarks_, current_landmarks_;
  // The previous frame's final pose (EndFrame): the landmark step's reference and the pose
  // the motion prior's covariance cov_ belongs to.
  Eigen::Isometry3d previous_final_ = Eigen::Isometry3d::Identity();
  bool has_previous_final_ = false;
  uint64_t landmark_frame_ = 0;
  bool has_previous_ = false;
  // Motion prior: covariance of (x, y, yaw) of the sensor at previous_final_; cov_updated_:
  // this frame's registration already set it.
  Eigen::Matrix3d cov_ = Eigen::Matrix3d::Zero();
  bool cov_updated_ = false;
  // Yaw drift calibration: the yaw corrections of drive steps and the distance behind them.
  double drift_correction_ = 0.0, drift_distance_ = 0.0;
  double YawDrift() const;  // rad per metre, the learned odometry yaw drift
  // cov_ carried from previous_final_ to `to` through the step between them (odometry belief).
  Eigen::Matrix3d PredictCovariance(const Eigen::Isometry3d& to) const;
};

}  // namespace ceilsim
