#include "localizer.h"

#include <cmath>
#include <cstdio>

#include "ceilsim/localization/registration_guard.h"
#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim {
namespace {

uint64_t VoxelKey(const Eigen::Vector3d& p, double voxel) {
  const Eigen::Vector3i v = (p / voxel).array().floor().cast<int>();
  const uint64_t b = uint64_t(1) << 20, m = (uint64_t(1) << 21) - 1;
  return ((uint64_t(int64_t(v.x()) + int64_t(b)) & m) << 42) |
         ((uint64_t(int64_t(v.y()) + int64_t(b)) & m) << 21) | (uint64_t(int64_t(v.z()) + int64_t(b)) & m);
}

}  // namespace

Localizer::Localizer(const LocalizationSettings& settings) : settings_(settings) {
  if (settings_.frame_to_frame) {
    localization::FrameToFrameOptions o;
    o.registration.method = settings_.point_to_plane ? localization::IcpMethod::kPointToPlane
                                                     : localization::IcpMethod::kPointToPoint;
    o.source_voxel = settings_.downsample;
    o.guard.min_fitness = settings_.min_fitness;
    o.guard.max_inlier_rmse = settings_.max_rmse;
    f2f_ = std::make_unique<localization::FrameToFrame>(o);
  }
}

LocalizationReport Localizer::Correct(const std::vector<Eigen::Vector3d>& body_points,
                                      Eigen::Isometry3d* pose) {
  LocalizationReport rep;
  if (settings_.mode != LocalizationMode::kIcp && settings_.mode != LocalizationMode::kBoth) return rep;
  if (body_points.size() < 10) {
    if (body_points.empty()) return rep;
    rep.attempted = true;
    rep.message = "too few points to register";
    return rep;
  }
  if (f2f_) {
    const Eigen::Isometry3d guess = has_previous_ ? previous_pose_.inverse() * *pose : Eigen::Isometry3d::Identity();
    const localization::FrameToFrameStep step = f2f_->Add(body_points, guess);
    rep.attempted = has_previous_;
    rep.accepted = step.accepted;
    rep.fitness = step.registration.fitness;
    rep.rmse = step.registration.inlier_rmse;
    rep.iterations = step.registration.iterations;
    rep.message = step.reason;
    if (has_previous_ && step.accepted) *pose = previous_pose_ * step.motion;
    previous_pose_ = *pose;
    has_previous_ = true;
    return rep;
  }
  if (target_.size() < 50) return rep;  // nothing to register against yet
  rep.attempted = true;
  const std::vector<Eigen::Vector3d> source = localization::VoxelDownsample(body_points, settings_.downsample);
  localization::RegistrationOptions o;
  o.method = settings_.point_to_plane ? localization::IcpMethod::kPointToPlane
                                      : localization::IcpMethod::kPointToPoint;
  o.convergence.max_correspondence_distance = settings_.max_correspondence;
  const localization::RegistrationResult r = localization::Register(source, target_, *pose, o);
  localization::RegistrationGuardOptions g;
  g.min_fitness = settings_.min_fitness;
  g.max_inlier_rmse = settings_.max_rmse;
  const localization::GuardVerdict v = localization::CheckRegistration(r, g);
  rep.fitness = r.fitness;
  rep.rmse = r.inlier_rmse;
  rep.iterations = r.iterations;
  rep.accepted = v.accepted;
  rep.message = v.accepted ? "" : "registration refused: " + v.reason + "; keeping odometry";
  if (v.accepted) *pose = r.pose;
  return rep;
}

void Localizer::AddToMap(const std::vector<Eigen::Vector3d>& body_points, const Eigen::Isometry3d& T) {
  if (f2f_) return;
  if (settings_.mode != LocalizationMode::kIcp && settings_.mode != LocalizationMode::kBoth) return;
  std::vector<Eigen::Vector3d> fresh;
  for (const Eigen::Vector3d& b : body_points) {
    const Eigen::Vector3d p = T * b;
    if (target_voxels_.insert(VoxelKey(p, settings_.map_voxel)).second) fresh.push_back(p);
  }
  if (fresh.empty()) return;
  if (target_.empty()) target_.Build(std::move(fresh));
  else target_.Add(fresh);
}

}  // namespace ceilsim
