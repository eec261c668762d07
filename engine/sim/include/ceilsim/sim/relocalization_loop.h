#pragma once
// Being lost, in the simulation loop (issue 6): after every measurement the loop judges the
// frame's scan-to-map registration (relocalization::LostDetector: fitness or inlier RMSE
// collapsed for 3 frames in a row), or sees that the robot was told it is lost
// (Simulation::TellLost, a scenario's {lost: true}). Then it relocalizes globally against the
// robot's OWN map (relocalization::Relocalizer: Monte-Carlo localization, hypotheses verified
// and refined by ICP) while the robot turns in place (a rotate recovery, as ROS move_base's),
// and puts the found pose into the robot's estimate. The search never reads the true pose.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ceilsim/mapping/point_map.h"
#include "ceilsim/relocalization/lost_detector.h"
#include "ceilsim/relocalization/relocalizer.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {

struct RelocalizationLoopOptions {
  relocalization::LostDetectorOptions detector;
  // A frame whose registration looks weak (fitness below suspect_fitness, or a bad frame for
  // the detector) is checked against the map: its planar scan (check_beams beams) at the
  // estimate, rays crossing solid map cells (scan_agreement.h). A kidnapped robot sees free
  // space where its map, at the wrong pose, has walls; a robot entering an unmapped room does
  // not (its ICP fitness drops too). Lost at once when >= max_contradicted of the beams are
  // contradicted. Needed because the frame is in the map before the next one registers: after
  // a kidnap the first frame's fitness collapses, the next ones match it.
  // The map the check and the search use is a copy taken every snapshot_every frames judged
  // good: the frames of a kidnap went into the robot's map at the wrong pose before they
  // could be judged (its phantom walls made the search fail in the tests).
  int snapshot_every = 10;
  double suspect_fitness = 0.5;
  double max_contradicted = 0.2;
  int check_beams = 180;
  // Nothing to register against is not a collapse. A weak frame whose checked scan lands
  // mostly where the map holds nothing (fewer than min_supported of its beams end within
  // support_distance of a mapped obstacle, or fewer than min_check_beams beams in the band:
  // a view of unmapped space or only of floor) is a dead-reckoning frame: the robot keeps
  // odometry and its growing uncertainty, and the frame leaves the detector's streak as it is.
  // So is a registration degenerate in every direction it solves for (LocalizationReport::
  // degenerate: 3 when planar, else 6).
  // A collapse (the scan lands on mapped structure and does not fit it) still counts.
  double support_distance = 1.0;  // m
  double min_supported = 0.5;
  int min_check_beams = 20;
  // Dead reckoning's growing uncertainty: since the last frame whose registration was accepted
  // with something to register against, the robot's own odometry belief
  // (localization.motion_distance_sigma, motion_turn_sigma, motion_yaw_per_m) gives a yaw
  // sigma (the per-metre drift adds linearly, the turn noise in quadrature) and a position
  // sigma (distance noise plus the yaw sigma over each metre driven). Beyond either bound the
  // robot is uncertain enough to look around and re-anchor: a search starts from its belief
  // (use_prior; its region, relocalizer.prior_radius / prior_turn, covers 3 sigma of them).
  // 0: off.
  double max_dead_reckoning_m = 0.5;
  double max_dead_reckoning_yaw = 0.1745;          // rad (10 deg)
  relocalization::RelocalizerOptions relocalizer;  // robot_radius: the scenario's
  // The search starts from the robot's belief (Relocalizer::SetPrior: the estimate when it
  // became lost; not when told lost, which says the belief is worthless): a place beyond
  // relocalizer.prior_radius of it is taken only when the belief's surroundings contradict
  // the scans (repeated space: racks, identical rooms).
  bool use_prior = true;
  double recovery_turn = kPi / 5;  // rad (36 deg) turned in place per frame
  int max_frames = 20;             // frames of one search; then it starts over (another seed)
  int max_searches = 3;            // searches before the loop gives up (the robot stays lost)
  // Throws InputError naming `relocalization_loop.<field>`.
  void Validate() const;
};

enum class LoopState { kTracking, kLost, kGaveUp };
const char* ToString(LoopState s);

struct RelocalizationEvent {  // one finished search, for reports
  int frame = 0;              // the simulation frame the robot became lost at
  std::string cause;          // "told lost" or the detector's reason
  bool found = false;
  int frames = 0;           // frames the search used (all searches of this episode)
  double compute_ms = 0.0;  // the relocalizer's Update calls plus its construction
  PlanarPose pose;          // the found pose (the estimate after)
};

class RelocalizationLoop {
 public:
  explicit RelocalizationLoop(const RelocalizationLoopOptions& options = {});
  ~RelocalizationLoop();

  // After every Simulation::Measure / Step of the normal loop: judges the last frame.
  // Returns the state after it (kLost: call Recover until it is kTracking again).
  LoopState Observe(Simulation& sim);
  // One recovery frame while lost: turn in place by recovery_turn, measure, update the search.
  // When the pose is found the estimate is set to it (Simulation::InjectOdometryError, the
  // robot's own correction), Simulation::ClearLost is called and the state is kTracking.
  LoopState Recover(Simulation& sim);
  // Observe, then Recover until tracking again or given up: what a headless loop calls after
  // each step. Returns the recovery frames run.
  int AfterStep(Simulation& sim);

  LoopState state() const { return state_; }
  bool searching() const { return state_ == LoopState::kLost; }
  // The search's particles (empty unless searching or just after), and its refined
  // hypotheses, best first: what the environment panel draws.
  const std::vector<relocalization::Particle>& hypotheses() const;
  const std::vector<PlanarPose>& tracked() const;
  const relocalization::RelocalizationStep& last_step() const { return last_step_; }
  const std::vector<RelocalizationEvent>& events() const { return events_; }
  const relocalization::LostVerdict& last_verdict() const { return verdict_; }
  // The last suspect frame's check: beams, explained, contradicted (0 beams: none yet).
  const relocalization::ScanAgreement& last_check() const { return check_; }
  int checks() const { return checks_; }  // suspect frames checked against the map
  // Of the last check's beams, the share ending within support_distance of a mapped obstacle.
  double last_supported_share() const { return supported_share_; }
  // Weak frames with nothing in the map to register against (not counted as collapsed).
  int unsupported_frames() const { return unsupported_; }
  // Dead reckoning since the last anchored frame: 1-sigma position (m) and yaw (rad).
  double dead_reckoning_sigma_m() const { return dr_position_; }
  double dead_reckoning_sigma_yaw() const { return DeadReckoningYaw(); }
  // Forget the search (another world, a reset robot).
  void Reset();

 private:
  void StartSearch(Simulation& sim, const std::string& cause);
  // The last frame's scan at the estimate against the current map; *supported: the share of
  // its beams ending within support_distance of a mapped obstacle.
  relocalization::ScanAgreement CheckAgainstMap(const Simulation& sim, double* supported) const;
  const PointCloud& MapForSearch(const Simulation& sim);
  void UpdateSearch(Simulation& sim);

  RelocalizationLoopOptions options_;
  relocalization::LostDetector detector_;
  relocalization::LostVerdict verdict_;
  relocalization::ScanAgreement check_;
  int checks_ = 0;
  double supported_share_ = 0.0;
  int unsupported_ = 0;
  // Dead reckoning since the last anchored frame: metres driven, the turn noise's variance,
  // the yaw drift's share (rad), the position sigma (m).
  double dr_distance_ = 0.0, dr_turn_var_ = 0.0, dr_drift_ = 0.0, dr_position_ = 0.0;
  double DeadReckoningYaw() const;
  void AnchorDeadReckoning() { dr_distance_ = dr_turn_var_ = dr_drift_ = dr_position_ = 0.0; }
  // The map at the last good snapshot frame, copied as a PointMap (an assignment that reuses
  // its storage; ToCloud's sort is paid only when a check or a search reads it), its cloud
  // made on first use, and scratch.
  PointMap snapshot_map_;
  mutable PointCloud snapshot_;
  mutable bool snapshot_stale_ = false;
  PointCloud current_;
  const PointCloud& Snapshot() const;
  int snapshot_frame_ = -1;
  std::unique_ptr<relocalization::Relocalizer> reloc_;
  relocalization::RelocalizationStep last_step_;
  LoopState state_ = LoopState::kTracking;
  std::vector<RelocalizationEvent> events_;
  size_t frames_seen_ = 0;  // sim.frames().size() at the last Observe/Recover
  Pose last_odometry_;      // the dead-reckoning camera pose of the search's last frame
  int search_frames_ = 0, searches_ = 0;
  bool search_prior_ = false;  // this episode's searches start from the belief
};

}  // namespace ceilsim
