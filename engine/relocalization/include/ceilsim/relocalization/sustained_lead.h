#pragma once
// Uniqueness evidence accumulated over consecutive frames of a search. Each frame, the best
// hypothesis leads the best DISTINCT other by `lead` (scores over all the scans so far). A lead
// of unique_margin settles it at once; a smaller one, of at least sustained_margin, settles it
// when the same place (within distinct_distance and distinct_turn of the previous frame's best,
// moved by the odometry) also led by at least sustained_margin in the previous frame: two
// consecutive frames, each with one more view, picked the same place over every other.
#include "ceilsim/robot/robot.h"

namespace ceilsim::relocalization {

struct SustainedLeadOptions {
  double unique_margin = 0.05;
  double sustained_margin = 0.03;
  double distinct_distance = 0.5;  // m
  double distinct_turn = 0.349;    // rad (20 deg)
};

class SustainedLead {
 public:
  explicit SustainedLead(const SustainedLeadOptions& options = {}) : options_(options) {}
  void Reset() { frames_ = 0; }
  // The robot moved (drive, then turn) since the last Observe: the leader moves with it.
  void Move(double distance, double turn) { leader_ = Compose(leader_, distance, turn); }
  // This frame's best and its lead. Returns true when the lead settles the best as unique.
  bool Observe(const PlanarPose& best, double lead);
  // Whether the last Observe was settled by the sustained lead rather than unique_margin.
  bool held() const { return held_; }
  int frames() const { return frames_; }  // consecutive frames the current place has led

 private:
  SustainedLeadOptions options_;
  PlanarPose leader_;
  double lead_ = 0.0;
  int frames_ = 0;
  bool held_ = false;
};

}  // namespace ceilsim::relocalization
