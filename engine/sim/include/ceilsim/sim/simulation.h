#pragma once
// The simulation: world + camera + robot + map. It alone holds the true pose. A step applies
// one motion (the true pose moves, stopped by walls; the robot gets noisy odometry), then
// measures, localizes with the robot's own data, back-projects with the ESTIMATED pose and
// inserts into the map.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/io.h"
#include "ceilsim/landmarks/landmark.h"
#include "ceilsim/robot/robot.h"
#include "ceilsim/sim/scenario.h"
#include "ceilsim/world/world.h"

namespace ceilsim {

class PointMap;
class Localizer;

struct StepTimings {  // milliseconds
  double render = 0, backproject = 0, localize = 0, insert = 0, total = 0;
  double target = 0;      // of insert: the ICP target's upkeep (Localizer::AddToMap)
  double scoring = 0;     // after the step (not in total): ground-truth scoring of the frame
  double map_insert = 0;  // of `insert`: the robot's map alone (the rest is the ICP target)
};

struct LocalizationReport {
  bool attempted = false;
  bool accepted = false;  // false: the robot kept the odometry pose (and says why)
  double fitness = 0.0, rmse = 0.0;
  int iterations = 0;
  double information_min = 0.0;  // smallest eigenvalue of the scan's information (ICP)
  int degenerate = 0;            // directions the scan left to odometry (ICP)
  // The robot's belief of its own uncertainty after the step (motion prior, ICP): 1-sigma of
  // the position along its worst direction (m) and of the yaw (rad); 0 when not tracked.
  double position_sigma = 0.0, yaw_sigma = 0.0;
  double yaw_drift = 0.0;  // rad per metre: the odometry yaw drift the robot has learned (ICP)
  // The registration's move from the odometry prediction (ICP with the odometry gate on):
  // position (m), yaw (rad), and how many sigmas of the motion prior the gate found it; 0 when
  // not computed.
  double correction_m = 0.0, correction_yaw = 0.0, correction_sigmas = 0.0;
  // The odometry gate refused the registration's position (the yaw may still have been taken,
  // LocalizationSettings::gate_keeps_yaw; then `accepted` is true).
  bool gated = false;
  std::string message;
};

struct FrameRecord {
  int index = 0;
  double timestamp = 0.0;
  // Camera poses. `estimate` is the robot's latest belief of where it was at this frame (the
  // pose graph moves it when it closes a loop); `online` what it believed at the time.
  Pose truth, odometry, estimate, online;
  // What the wheels reported since the previous frame, composed in the base frame at the
  // previous frame (x forward, y left, yaw; a single drive d is exactly (d, 0, 0)), and whether
  // a bump stopped a motion. The robot's own data.
  PlanarPose odometry_delta;
  bool bumped = false;
  StepTimings timings;
  LocalizationReport localization;
  size_t map_points = 0;
};

// Landmark detections scored against the world's true corners (simulator only).
struct LandmarkTotals {
  size_t frames = 0, detections = 0, true_positives = 0, false_positives = 0;
  size_t visible = 0, matched = 0;  // visible true corners, and those with a detection
  double precision() const {
    return detections ? double(true_positives) / double(true_positives + false_positives) : 0.0;
  }
  double recall() const { return visible ? double(matched) / double(visible) : 0.0; }
};

class Simulation {
 public:
  // Loads the scenario's world (throws InputError on bad input).
  explicit Simulation(const Scenario& scenario);
  Simulation(const Scenario& scenario, World world);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // --- Motions (true pose; the robot gets odometry). Return false when stopped by a bump. ---
  bool Drive(double metres);
  bool Turn(double radians);
  void SetSensorHeight(double z);
  void SetSensorPitch(double pitch);
  // Moves the true pose without telling the robot. Throws InputError if the pose is not free.
  void Kidnap(const PlanarPose& true_pose);
  // Adds an error to the robot's estimate now (as a sudden odometry slip).
  void InjectOdometryError(double dx, double dy, double dyaw);

  // Renders, localizes and inserts. Returns the frame's record. With localization mode
  // kExternal the frame is left open instead: nothing localizes it and it enters the map at
  // the pose SetEstimate gives (or at the robot's odometry belief when the next frame starts,
  // or FinishFrame is called, first).
  const FrameRecord& Measure();
  // kExternal only (throws InputError otherwise, or for a non-finite pose): the camera pose an
  // outside localizer estimated for the open frame. The frame is inserted into the map at
  // exactly this pose and recorded as its estimate; the robot's planar belief (x, y, yaw)
  // becomes the pose's, and odometry continues from it. Without an open frame only the belief
  // changes (e.g. before the first frame).
  void SetEstimate(const Pose& camera_pose);
  // Inserts the open frame (kExternal) at the robot's current belief; no-op without one.
  void FinishFrame();
  bool frame_open() const { return open_frame_; }
  // Applies a motion and measures (kMeasure only measures).
  const FrameRecord& Step(const Motion& m);
  // The scripted motions (tour or scenario list, split); StepScript runs the next one.
  bool ScriptDone() const { return script_pos_ >= script_.size(); }
  size_t ScriptPosition() const { return script_pos_; }
  size_t ScriptLength() const { return script_.size(); }
  bool StepScript();

  void ResetMap();
  void ResetRobot();  // true pose and estimate back to the start, trails cleared
  // Replaces the world (keeps the old one when loading fails: throws before changing anything).
  void LoadWorld(const std::string& path_or_default);
  // Changes settings; takes effect at the next Measure().
  void SetCamera(const CameraOptions& c);
  void SetMapSettings(const MapSettings& m);  // resets the map
  void SetOdometryNoise(const OdometryNoise& n);
  void SetLocalization(const LocalizationSettings& l);

  // --- Read access. ---
  const Scenario& scenario() const { return scenario_; }
  const World& world() const { return *world_; }
  const PlanarPose& true_pose() const { return truth_; }
  Pose TrueCameraPose() const;
  const Robot& robot() const { return robot_; }
  const PointMap& map() const { return *map_; }
  const Measurement& last_measurement() const { return last_; }
  const std::vector<Eigen::Vector3d>& last_points_world() const { return last_points_world_; }
  const std::vector<FrameRecord>& frames() const { return frames_; }
  const std::vector<PlanarPose>& true_trail() const { return true_trail_; }
  const std::vector<PlanarPose>& estimate_trail() const { return estimate_trail_; }
  int bumps() const { return bumps_; }
  // Landmarks the robot detected in the last frame (camera body frame).
  const std::vector<Landmark>& last_landmarks() const;
  // Detector precision/recall so far, scored every `landmark_score_every` frames (0 = never).
  const LandmarkTotals& landmark_totals() const;
  void set_landmark_score_every(int n) { landmark_score_every_ = n; }
  // Tells the robot it is lost (it must relocalize before trusting its estimate).
  void TellLost() { lost_ = true; }
  // The robot has relocalized (RelocalizationLoop), or the flag is dropped.
  void ClearLost() { lost_ = false; }
  bool lost() const { return lost_; }
  // While paused, Measure() registers nothing into the robot's map (point map and ICP target):
  // a relocalization search pauses it, since its frames' estimates are not yet trusted.
  // Resuming starts a new chain in the pose graph (the estimate may have jumped meanwhile).
  void PauseMapping(bool paused);
  bool mapping_paused() const { return mapping_paused_; }
  double distance_travelled() const { return distance_; }

  // Ground-truth scoring of the current map (simulator only).
  struct MapScore {
    double accuracy_mean = 0, accuracy_max = 0, completeness = 0;
    double accuracy_p95 = 0, accuracy_p99 = 0;
    // By the range of the measurement that made each point (0-2, 2-4, 4-6, 6-8 m; 8 m and
    // beyond count in the last band). The fused map keeps the range of the nearest measurement
    // merged into each surfel; the report's map keeps none, so for it the simulator records,
    // beside the map and outside the robot, the nearest range of the measurements inserted into
    // each voxel of side map.threshold, and a point takes its voxel's (or, when its average moved
    // it out, the nearest of its 26 neighbours'); points with neither are `unbanded`.
    struct Band {
      double lo = 0, hi = 0, mean = 0, p95 = 0;
      size_t points = 0;
    };
    std::vector<Band> bands;
    size_t unbanded = 0;
  };
  MapScore ScoreMap() const;
  // Scoring beside the next step (docs/evaluation.md "Scoring beside the next step"): with it
  // on, a frame's ground-truth scoring (noiseless view, seen surface, landmark score) runs on
  // a thread of its own, frames in order, up to kScoringDepth frames behind the step; every
  // score is the same as without it. ScoreMap, landmark_totals and last_landmarks wait for it;
  // FinishScoring also fills the frames' timings.scoring (call it before reading them).
  // `nice` (Linux, 0..19): the scoring thread's nice value above the process's, so that the
  // step's threads take a core first when both want it (never changes what is computed).
  static constexpr size_t kScoringDepth = 4;
  void OverlapScoring(bool on, int nice = 0);
  bool overlapped_scoring() const;
  void WaitScoring() const;
  void FinishScoring();
  // Trajectories in TUM form (camera optical frame).
  std::vector<StampedPose> TrueTrajectory() const;
  std::vector<StampedPose> OdometryTrajectory() const;
  std::vector<StampedPose> EstimatedTrajectory() const;  // the latest belief (pose graph)
  std::vector<StampedPose> OnlineTrajectory() const;     // as believed at each frame
  // Pose graph statistics (0 without one): keyframes and loop closures so far.
  size_t keyframes() const;
  int loop_closures() const;

 private:
  struct Impl;
  void Init();
  void InsertOpenFrame(const Eigen::Isometry3d& T);  // kExternal: the open frame at T
  LocalizationReport Localize(const std::vector<Eigen::Vector3d>& body_points);
  void ResetLocalizer();
  // map.method report: the nearest range inserted into each voxel (MapScore::bands).
  void RecordReportRanges(const std::vector<Eigen::Vector3d>& body, const Eigen::Isometry3d& T);
  double FreeDistance(const PlanarPose& from, double distance) const;
  bool DiscFree(double x, double y) const;

  Scenario scenario_;
  // Before world_: a move assignment replaces impl_ (whose scoring jobs read *world_) first.
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<World> world_;
  std::unique_ptr<PointMap> map_;
  std::unique_ptr<Localizer> localizer_;
  bool lost_ = false;
  bool mapping_paused_ = false;
  int landmark_score_every_ = 5;
  PlanarPose truth_;
  PlanarPose odometry_only_;  // pure dead reckoning, for comparison
  Robot robot_;
  Rng odometry_rng_{0};
  Measurement last_;
  std::vector<Eigen::Vector3d> last_points_world_;
  std::vector<FrameRecord> frames_;
  std::vector<PlanarPose> true_trail_, estimate_trail_;
  std::vector<Motion> script_;
  size_t script_pos_ = 0;
  int bumps_ = 0;
  double distance_ = 0.0;
  uint64_t frame_counter_ = 0;
  std::vector<size_t> graph_records_;  // frames_ index of each frame the pose graph holds
  PlanarPose odometry_delta_;          // odometry since the last frame (FrameRecord)
  bool bumped_since_frame_ = false;
  bool open_frame_ = false;                 // kExternal: the last frame awaits its pose
  std::vector<Eigen::Vector3d> open_body_;  // its body-frame points
};

}  // namespace ceilsim
