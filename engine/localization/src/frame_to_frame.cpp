#include "ceilsim/localization/frame_to_frame.h"

#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim::localization {

void FrameToFrameOptions::Validate() const {
  registration.Validate();
  threshold.Validate();
  guard.Validate();
  target.Validate();
  VoxelDownsample({}, source_voxel);  // throws InputError for a non-positive size
  VoxelDownsample({}, target_voxel);
}

FrameToFrame::FrameToFrame(const FrameToFrameOptions& options)
    : options_(options), threshold_(options.threshold), previous_() {
  options_.Validate();
  previous_ = TargetIndex(std::vector<Eigen::Vector3d>{}, {}, options_.target);
}

FrameToFrameStep FrameToFrame::Add(const std::vector<Eigen::Vector3d>& scan,
                                   const Eigen::Isometry3d& motion_guess) {
  FrameToFrameStep step;
  step.motion = motion_guess;
  if (previous_.empty()) {
    step.reason = "first frame";
  } else {
    RegistrationOptions reg = options_.registration;
    if (options_.adaptive_threshold) {
      reg.convergence.max_correspondence_distance = threshold_.CorrespondenceDistance();
      reg.kernel_scale = threshold_.KernelScale();
    }
    const std::vector<Eigen::Vector3d> source = VoxelDownsample(scan, options_.source_voxel);
    step.registration = Register(source, previous_, motion_guess, reg);
    const GuardVerdict verdict = CheckRegistration(step.registration, options_.guard);
    step.accepted = verdict.accepted;
    step.reason = verdict.reason;
    if (step.accepted) {
      step.motion = step.registration.pose;
      threshold_.UpdateModelDeviation(motion_guess.inverse() * step.motion);
    }
  }
  previous_.Build(VoxelDownsample(scan, options_.target_voxel));
  return step;
}

}  // namespace ceilsim::localization
