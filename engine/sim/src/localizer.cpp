#include "localizer.h"

#include <cmath>
#include <cstdio>

#include "ceilsim/landmarks/landmark_association.h"
#include "ceilsim/landmarks/landmark_pose.h"
#include "ceilsim/localization/registration_guard.h"
#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim {
namespace {

uint64_t VoxelKey(const Eigen::Vector3d& p, double voxel) {
  const Eigen::Vector3i v = (p / voxel).array().floor().cast<int>();
  const uint64_t b = uint64_t(1) << 20, m = (uint64_t(1) << 21) - 1;
  return ((uint64_t(int64_t(v.x()) + int64_t(b)) & m) << 42) |
         ((uint64_t(int64_t(v.y()) + int64_t(b)) & m) << 21) |
         (uint64_t(int64_t(v.z()) + int64_t(b)) & m);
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
  if (settings_.mode != LocalizationMode::kIcp && settings_.mode != LocalizationMode::kBoth)
    return rep;
  if (body_points.size() < 10) {
    if (body_points.empty()) return rep;
    rep.attempted = true;
    rep.message = "too few points to register";
    return rep;
  }
  if (f2f_) {
    const Eigen::Isometry3d guess =
        has_previous_ ? previous_pose_.inverse() * *pose : Eigen::Isometry3d::Identity();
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
  std::vector<Eigen::Vector3d> near;
  near.reserve(body_points.size());
  for (const Eigen::Vector3d& b : body_points)
    if (b.norm() <= settings_.max_range) near.push_back(b);
  const std::vector<Eigen::Vector3d> source =
      localization::VoxelDownsample(near, settings_.downsample);
  if (source.size() < 10) {
    rep.message = "too few points within " + std::to_string(settings_.max_range) + " m to register";
    return rep;
  }
  localization::RegistrationOptions o;
  o.method = settings_.point_to_plane ? localization::IcpMethod::kPointToPlane
                                      : localization::IcpMethod::kPointToPoint;
  o.convergence.max_correspondence_distance = settings_.max_correspondence;
  // Point residuals are not independent (the map and the scan share systematic errors), so the
  // scan counts as prior_effective_points independent measurements against the prior.
  const double n_eff = settings_.prior_effective_points > 0
                           ? double(source.size()) / settings_.prior_effective_points
                           : 1.0;
  const double wt =
      n_eff * std::pow(settings_.residual_sigma / settings_.prior_sigma_translation, 2);
  const double wr = n_eff * std::pow(settings_.residual_sigma / settings_.prior_sigma_rotation, 2);
  const double fixed = settings_.planar ? 1e8 : 0.0;  // z, roll, pitch held at the mount's values
  o.prior_weight << wt, wt, std::max(wt, fixed), std::max(wr, fixed), std::max(wr, fixed), wr;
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

namespace {
DetectorOptions DetectorFor(const Eigen::Isometry3d& world_from_body) {
  DetectorOptions o;
  // Gravity in the body frame from the mount's known tilt (yaw does not matter).
  o.crease.gravity = world_from_body.linear().transpose() * Eigen::Vector3d(0, 0, -1);
  return o;
}
}  // namespace

void Localizer::DetectOnly(const Measurement& m, const Eigen::Isometry3d& pose) {
  current_landmarks_ = DetectLandmarks(m, DetectorFor(pose));
}

LocalizationReport Localizer::CorrectWithLandmarks(const Measurement& m, Eigen::Isometry3d* pose) {
  LocalizationReport rep;
  current_landmarks_ = DetectLandmarks(m, DetectorFor(*pose));
  if (!has_landmark_reference_ || previous_landmarks_.empty() || current_landmarks_.empty())
    return rep;
  rep.attempted = true;
  // Predicted motion T(current <- previous) from odometry.
  const Eigen::Isometry3d predicted = pose->inverse() * landmark_reference_;
  AssociationOptions ao;
  const std::vector<LandmarkMatch> matches =
      AssociateLandmarks(previous_landmarks_, current_landmarks_, predicted, ao);
  LandmarkPoseOptions po;
  po.seed = landmark_frame_;
  const LandmarkPoseResult r = EstimatePoseFromLandmarks(matches, po);
  rep.fitness = matches.empty() ? 0.0 : double(r.inliers.size()) / double(matches.size());
  rep.rmse = r.rmse;
  if (!r.ok || r.inliers.size() < 4) {
    rep.message = "landmarks: " + std::to_string(r.inliers.size()) + " inliers of " +
                  std::to_string(matches.size()) + " matches; keeping odometry";
    return rep;
  }
  // The corners must span more than one vertical line to fix yaw and both translations.
  double spread = 0.0;
  const Eigen::Vector3d& a = matches[size_t(r.inliers[0])].target;
  for (int i : r.inliers)
    spread = std::max(spread, (matches[size_t(i)].target - a).head<2>().norm());
  if (spread < 0.3) {
    rep.message = "landmarks: inliers on one edge only; keeping odometry";
    return rep;
  }
  Eigen::Isometry3d corrected = landmark_reference_ * r.transform.inverse();
  // Keep the mount's known height and tilt: take x, y, yaw only.
  const Pose p = Pose::FromIsometry(corrected), q = Pose::FromIsometry(*pose);
  Pose out = q;
  out.position.x() = p.position.x();
  out.position.y() = p.position.y();
  out.yaw = p.yaw;
  const double dev = (out.position - q.position).norm();
  if (dev > 0.2 || std::abs(WrapAngle(out.yaw - q.yaw)) > Deg2Rad(5.0)) {
    rep.message = "landmarks: correction too far from odometry; refused";
    return rep;
  }
  rep.accepted = true;
  rep.iterations = int(r.inliers.size());
  *pose = out.ToIsometry();
  return rep;
}

void Localizer::EndFrame(const Eigen::Isometry3d& final_pose) {
  previous_landmarks_ = current_landmarks_;
  landmark_reference_ = final_pose;
  has_landmark_reference_ = true;
  ++landmark_frame_;
}

void Localizer::AddToMap(const std::vector<Eigen::Vector3d>& body_points,
                         const Eigen::Isometry3d& T) {
  if (f2f_) return;
  if (settings_.mode != LocalizationMode::kIcp && settings_.mode != LocalizationMode::kBoth) return;
  for (const Eigen::Vector3d& b : body_points) {
    if (b.norm() > settings_.max_range) continue;
    const Eigen::Vector3d p = T * b;
    const auto [it, fresh] = voxel_slot_.emplace(VoxelKey(p, settings_.map_voxel), voxels_.size());
    if (fresh) voxels_.emplace_back();
    VoxelSum& v = voxels_[it->second];
    v.sum += p;
    ++v.count;
  }
  auto centroid = [](const VoxelSum& v) { return Eigen::Vector3d(v.sum / double(v.count)); };
  // Rebuild from the refined centroids every few frames; in between append new voxels only.
  if (++frames_since_rebuild_ >= settings_.rebuild_every || target_.empty()) {
    std::vector<Eigen::Vector3d> all;
    all.reserve(voxels_.size());
    for (const VoxelSum& v : voxels_) all.push_back(centroid(v));
    if (!all.empty()) target_.Build(std::move(all));
    indexed_ = voxels_.size();
    frames_since_rebuild_ = 0;
  } else if (indexed_ < voxels_.size()) {
    std::vector<Eigen::Vector3d> fresh;
    for (size_t i = indexed_; i < voxels_.size(); ++i) fresh.push_back(centroid(voxels_[i]));
    target_.Add(fresh);
    indexed_ = voxels_.size();
  }
}

}  // namespace ceilsim
