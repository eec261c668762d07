#pragma once
// The back end of the robot's SLAM: keyframes, a pose graph over them, and loop closure by
// scan-to-submap ICP (docs/localization.md "Pose graph and loop closure").
//
// Every frame is offered with its downsampled scan and the front end's (scan-to-map ICP)
// pose. One that has moved keyframe_distance or turned keyframe_turn since the last keyframe
// becomes one: a node of the graph, joined to the previous keyframe by
//   - an odometry edge: the robot's own odometry between the two, with the covariance its
//     belief of its odometry noise gives (MotionNoiseBelief), and
//   - a chain edge: the front end's own motion between the two (front_end_edges, default),
//     or its scan registered against a submap of the last local_keyframes keyframes (not
//     against the whole map: an edge must not already contain what a loop closure would tell).
// It then tries to close loops: against a submap of the keyframes it left more than
// loop_min_travel metres of path ago and that lie within loop_radius. A registration that
// converges, fits (min_fitness, max_rmse), constrains x, y and yaw (no degenerate direction)
// and moves the pose less than loop_max_translation / loop_max_rotation is a loop edge
// (Cauchy kernel), and the graph is optimized. Frames between keyframes follow their keyframe.
// Poses are the sensor's; the graph moves x, y and yaw and keeps each frame's z, roll, pitch.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ceilsim/localization/motion_prior.h"
#include "ceilsim/localization/pose_graph.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/target_index.h"

namespace ceilsim::localization {

struct KeyframeGraphOptions {
  double keyframe_distance = 0.3;          // m travelled since the last keyframe
  double keyframe_turn = 0.1745329251994;  // rad turned since the last keyframe (10 deg)
  int local_keyframes = 6;                 // keyframes in the local edge's submap
  // Chain edges from the front end instead of local registrations: the front end's own motion
  // between consecutive keyframes (scan-to-map ICP, locally consistent), with the covariance
  // chain_sigma_floor + chain_sigma_per_m * d (translation) and chain_yaw_sigma_floor +
  // chain_yaw_sigma_per_m * d + chain_yaw_sigma_per_rad * |turn| (yaw) over d metres driven.
  // Without loops the graph then reproduces the front end; a loop closure bends the chain
  // back onto the old map.
  bool front_end_edges = true;
  double chain_sigma_floor = 0.002;       // m
  double chain_sigma_per_m = 0.02;        // m per m
  double chain_yaw_sigma_floor = 0.0002;  // rad
  double chain_yaw_sigma_per_m = 0.002;   // rad per m
  double chain_yaw_sigma_per_rad = 0.01;  // rad per rad
  double loop_min_travel = 4.0;           // m of path between a keyframe and those it closes on
  double loop_radius = 2.5;               // m: keyframes this near (graph poses) form the submap
  int loop_keyframes = 12;                // at most this many, the nearest
  double submap_voxel = 0.05;             // m: submap points are voxel centroids of this side
  double min_fitness = 0.6;
  double max_rmse = 0.03;                   // m
  double loop_max_translation = 0.3;        // m
  double loop_max_rotation = 0.0872664626;  // rad (5 deg)
  // A scan's information (J^T W J of its registration, weight-1 point units) counts as
  // information_share / residual_sigma^2 per unit, as in the front end.
  double information_share = 0.3;
  double residual_sigma = 0.01;      // m
  RegistrationOptions registration;  // planar point-to-plane by default (constructor)
  TargetIndexOptions target;
  MotionNoiseBelief odometry;
  PoseGraphOptions optimizer;
  KeyframeGraphOptions();
  // Throws InputError naming the field when a value is out of range.
  void Validate() const;
};

struct KeyframeStep {
  bool keyframe = false;    // this frame became a keyframe
  bool local_edge = false;  // its chain edge was added (front end) or its local registration
                            // accepted
  int loop_edges = 0;       // loop closures added for it
  bool optimized = false;   // the graph was optimized: every pose may have moved
  double max_shift = 0.0;   // m: the largest keyframe move of that optimization
  double max_turn = 0.0;    // rad: the largest keyframe turn of that optimization
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // this frame's pose after the step
  std::string message;  // why a registration was refused, if one was
};

class KeyframeGraph {
 public:
  explicit KeyframeGraph(const KeyframeGraphOptions& options = {});

  // Offers frame number frames() (body-frame scan with one weight per point, e.g. its inverse
  // depth variance against residual_sigma; empty = all 1) at front-end pose `pose`;
  // `odometry_prediction` is the pose odometry alone predicted for it from the previous
  // frame's pose (the previous step's returned pose); for the first frame, `pose`.
  // The caller moves its estimate to the returned pose (it differs only when optimized).
  KeyframeStep AddFrame(const std::vector<Eigen::Vector3d>& scan,
                        const std::vector<double>& weights, const Eigen::Isometry3d& pose,
                        const Eigen::Isometry3d& odometry_prediction);
  // The next keyframe gets no local edge and an odometry edge of negligible information (the
  // robot was kidnapped, relocalized or its estimate was reset): only loop closures tie it.
  void BreakChain() { chain_broken_ = true; }

  size_t frames() const { return frame_parent_.size(); }
  Eigen::Isometry3d FramePose(size_t frame) const;  // after the latest optimization
  size_t keyframes() const { return keyframes_.size(); }
  const PoseGraph& graph() const { return graph_; }
  int loop_closures() const { return loop_closures_; }

 private:
  struct Keyframe {
    std::vector<Eigen::Vector3d> scan;  // body frame
    std::vector<double> weights;
    Eigen::Isometry3d mount;  // the frame's pose: its z, roll and pitch are kept
    double travel = 0.0;      // m of path from the start to it
  };
  Eigen::Isometry3d ToIsometry(const Pose2& p, const Eigen::Isometry3d& mount) const;
  // Submap of the given keyframes at their graph poses (world frame).
  TargetIndex Submap(const std::vector<int>& keyframes) const;
  bool Acceptable(const RegistrationResult& r, bool check_degeneracy, std::string* why) const;
  // The scan's information in the error frame of an edge ending at pose `to`.
  Eigen::Matrix3d EdgeInformation(const RegistrationResult& r, double to_yaw) const;

  KeyframeGraphOptions options_;
  PoseGraph graph_;
  std::vector<Keyframe> keyframes_;
  std::vector<int> frame_parent_;      // keyframe each frame follows
  std::vector<Pose2> frame_relative_;  // its pose in that keyframe's frame
  std::vector<Eigen::Isometry3d> frame_mount_;
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();  // previous frame's output pose
  Pose2 odometry_since_;  // odometry since the last keyframe, in its frame
  Eigen::Matrix3d odometry_cov_ = Eigen::Matrix3d::Zero();
  double travel_ = 0.0;
  bool chain_broken_ = false;
  int loop_closures_ = 0;
};

Pose2 PlanarPart(const Eigen::Isometry3d& T);

}  // namespace ceilsim::localization
