#pragma once
// Frame-to-frame registration: each scan is registered against the previous scan with the
// same Register() API (target = previous frame, normals by PCA). The correspondence radius
// adapts as in KISS-ICP (AdaptiveThreshold) from how far the registered motion deviated from
// the caller's motion guess (wheel odometry or constant velocity). A collapsed registration
// (RegistrationGuard) is replaced by the guess.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "ceilsim/localization/adaptive_threshold.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/registration_guard.h"
#include "ceilsim/localization/target_index.h"

namespace ceilsim::localization {

struct FrameToFrameOptions {
  RegistrationOptions registration;    // max_correspondence_distance/kernel set adaptively
  double source_voxel = 0.05;          // metres: VoxelDownsample of each incoming scan
  double target_voxel = 0.02;          // metres: VoxelDownsample of the kept previous frame
  bool adaptive_threshold = true;      // false: use registration's fixed distance
  AdaptiveThresholdOptions threshold;  // KISS-ICP defaults, max_range = sensor range
  RegistrationGuardOptions guard;
  TargetIndexOptions target;
  void Validate() const;
};

struct FrameToFrameStep {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();  // T(previous <- current), used
  RegistrationResult registration;  // the raw result (pose = T(previous <- current))
  bool accepted = false;            // false: `motion` is the guess (first frame or collapse)
  std::string reason;               // why it was refused
};

class FrameToFrame {
 public:
  explicit FrameToFrame(const FrameToFrameOptions& options = {});
  // `scan`: points in the current body frame. `motion_guess`: predicted T(previous <- current).
  // The first call only stores the frame and returns the guess with accepted = false.
  FrameToFrameStep Add(const std::vector<Eigen::Vector3d>& scan,
                       const Eigen::Isometry3d& motion_guess);
  const AdaptiveThreshold& threshold() const { return threshold_; }
  bool has_previous() const { return !previous_.empty(); }

 private:
  FrameToFrameOptions options_;
  AdaptiveThreshold threshold_;
  TargetIndex previous_;
};

}  // namespace ceilsim::localization
