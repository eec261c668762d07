#include "ceilsim/localization/keyframe_graph.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "ceilsim/core/error.h"
#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim::localization {
namespace {

Eigen::Isometry3d Planar(const Pose2& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x, p.y, 0.0);
  return T;
}

// Omega expressed in a frame turned by yaw: blkdiag(R^T, 1) Omega blkdiag(R, 1).
Eigen::Matrix3d Turned(const Eigen::Matrix3d& omega, double yaw) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M.topLeftCorner<2, 2>() << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  const Eigen::Matrix3d out = M.transpose() * omega * M;
  return 0.5 * (out + out.transpose());
}

double Wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

Pose2 PlanarPart(const Eigen::Isometry3d& T) {
  return {T.translation().x(), T.translation().y(), std::atan2(T.linear()(1, 0), T.linear()(0, 0))};
}

KeyframeGraphOptions::KeyframeGraphOptions() {
  registration.method = IcpMethod::kPointToPlane;
  registration.planar = true;
  registration.degeneracy_threshold = 5.0;
  registration.convergence.max_correspondence_distance = 0.1;
  target.normal_neighbours = 20;
  target.project_to_surface = true;
  target.max_surface_variation = 0.1;
}

void KeyframeGraphOptions::Validate() const {
  auto positive = [](const char* field, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string("pose_graph.") + field + " = " + std::to_string(v) +
                       " must be > 0");
  };
  positive("keyframe_distance", keyframe_distance);
  positive("keyframe_turn", keyframe_turn);
  positive("loop_min_travel", loop_min_travel);
  positive("loop_radius", loop_radius);
  positive("submap_voxel", submap_voxel);
  positive("max_rmse", max_rmse);
  positive("loop_max_translation", loop_max_translation);
  positive("loop_max_rotation", loop_max_rotation);
  positive("information_share", information_share);
  positive("residual_sigma", residual_sigma);
  positive("chain_sigma_floor", chain_sigma_floor);
  positive("chain_yaw_sigma_floor", chain_yaw_sigma_floor);
  auto non_negative = [](const char* field, double v) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw InputError(std::string("pose_graph.") + field + " = " + std::to_string(v) +
                       " must be >= 0");
  };
  non_negative("chain_sigma_per_m", chain_sigma_per_m);
  non_negative("chain_yaw_sigma_per_m", chain_yaw_sigma_per_m);
  non_negative("chain_yaw_sigma_per_rad", chain_yaw_sigma_per_rad);
  if (local_keyframes < 1)
    throw InputError("pose_graph.local_keyframes = " + std::to_string(local_keyframes) +
                     " must be >= 1");
  if (loop_keyframes < 1)
    throw InputError("pose_graph.loop_keyframes = " + std::to_string(loop_keyframes) +
                     " must be >= 1");
  if (!(min_fitness >= 0.0 && min_fitness <= 1.0))
    throw InputError("pose_graph.min_fitness = " + std::to_string(min_fitness) +
                     " must be in [0, 1]");
  registration.Validate();
  target.Validate();
  odometry.Validate("pose_graph.odometry");
}

KeyframeGraph::KeyframeGraph(const KeyframeGraphOptions& options) : options_(options) {
  options_.Validate();
}

Eigen::Isometry3d KeyframeGraph::ToIsometry(const Pose2& p, const Eigen::Isometry3d& mount) const {
  const Pose2 m = PlanarPart(mount);
  Eigen::Isometry3d T = mount;
  T.linear() = Eigen::AngleAxisd(p.yaw - m.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               mount.linear();
  T.translation().x() = p.x;
  T.translation().y() = p.y;
  return T;
}

Eigen::Isometry3d KeyframeGraph::FramePose(size_t f) const {
  const int k = frame_parent_.at(f);
  return ToIsometry(Compose(graph_.nodes()[size_t(k)], frame_relative_[f]), frame_mount_[f]);
}

TargetIndex KeyframeGraph::Submap(const std::vector<int>& ids) const {
  // Voxel centroids weighted by each point's weight; the crease test's noise per voxel is the
  // harmonic mean of its points' variances residual_sigma^2 / weight.
  std::unordered_map<uint64_t, size_t> slot;
  std::vector<Eigen::Vector3d> sum;
  std::vector<double> wsum, count, inverse_variance;
  const double s2 = options_.residual_sigma * options_.residual_sigma;
  for (const int id : ids) {
    const Keyframe& kf = keyframes_[size_t(id)];
    const Eigen::Isometry3d T = ToIsometry(graph_.nodes()[size_t(id)], kf.mount);
    for (size_t i = 0; i < kf.scan.size(); ++i) {
      const Eigen::Vector3d q = T * kf.scan[i];
      const double w = kf.weights.empty() ? 1.0 : kf.weights[i];
      if (!(w > 0.0)) continue;
      const auto [it, fresh] = slot.emplace(PackedVoxelKey(q, options_.submap_voxel), sum.size());
      if (fresh) {
        sum.emplace_back(Eigen::Vector3d::Zero());
        wsum.push_back(0.0);
        count.push_back(0.0);
        inverse_variance.push_back(0.0);
      }
      sum[it->second] += w * q;
      wsum[it->second] += w;
      count[it->second] += 1.0;
      inverse_variance[it->second] += w / s2;
    }
  }
  std::vector<Eigen::Vector3d> points(sum.size());
  std::vector<double> variances;
  for (size_t i = 0; i < sum.size(); ++i) points[i] = sum[i] / wsum[i];
  if (options_.target.max_surface_variation > 0.0) {
    variances.resize(sum.size());
    for (size_t i = 0; i < sum.size(); ++i) variances[i] = count[i] / inverse_variance[i];
  }
  TargetIndex t(options_.target);
  if (!points.empty()) t.Build(std::move(points), {}, std::move(variances));
  return t;
}

bool KeyframeGraph::Acceptable(const RegistrationResult& r, bool loop, std::string* why) const {
  if (r.fitness < options_.min_fitness) {
    *why = "fitness " + std::to_string(r.fitness) + " < " + std::to_string(options_.min_fitness);
    return false;
  }
  if (r.inlier_rmse > options_.max_rmse) {
    *why = "rmse " + std::to_string(r.inlier_rmse) + " m > " + std::to_string(options_.max_rmse);
    return false;
  }
  if (loop && !r.converged) {
    *why = "did not converge";
    return false;
  }
  if (loop && r.degenerate_directions > 0) {
    *why = std::to_string(r.degenerate_directions) + " unconstrained direction(s)";
    return false;
  }
  return true;
}

Eigen::Matrix3d KeyframeGraph::EdgeInformation(const RegistrationResult& r, double to_yaw) const {
  // ICP's information is over world-frame (x, y) and the yaw about the sensor; the edge's
  // error is in the frame of the pose it ends at.
  const int idx[3] = {0, 1, 5};
  const double unit = options_.information_share / std::pow(options_.residual_sigma, 2);
  Eigen::Matrix3d I;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) I(a, b) = unit * r.information(idx[a], idx[b]);
  return Turned(I, to_yaw);
}

KeyframeStep KeyframeGraph::AddFrame(const std::vector<Eigen::Vector3d>& scan,
                                     const std::vector<double>& weights,
                                     const Eigen::Isometry3d& pose,
                                     const Eigen::Isometry3d& odometry_prediction) {
  if (!weights.empty() && weights.size() != scan.size())
    throw std::invalid_argument("KeyframeGraph::AddFrame: " + std::to_string(weights.size()) +
                                " weights for " + std::to_string(scan.size()) + " points");
  KeyframeStep step;
  step.pose = pose;
  const Pose2 p = PlanarPart(pose);
  const bool first = frame_parent_.empty();
  if (!first) {
    // Odometry since the last keyframe, and its covariance by the robot's noise belief.
    const Pose2 inc = Between(PlanarPart(last_pose_), PlanarPart(odometry_prediction));
    const Pose2 next = Compose(odometry_since_, inc);
    odometry_cov_ = PropagateCovariance(odometry_cov_, Planar(odometry_since_), Planar(next),
                                        options_.odometry);
    odometry_since_ = next;
    travel_ += std::hypot(pose.translation().x() - last_pose_.translation().x(),
                          pose.translation().y() - last_pose_.translation().y());
  }
  bool make_keyframe = first;
  if (!first) {
    const Pose2 rel = Between(graph_.nodes()[keyframes_.size() - 1], p);
    make_keyframe = std::hypot(rel.x, rel.y) >= options_.keyframe_distance ||
                    std::abs(rel.yaw) >= options_.keyframe_turn;
    if (!make_keyframe) {
      frame_parent_.push_back(int(keyframes_.size()) - 1);
      frame_relative_.push_back(rel);
      frame_mount_.push_back(pose);
      last_pose_ = pose;
      return step;
    }
  }
  step.keyframe = true;
  const int k = graph_.AddNode(p);
  keyframes_.push_back({scan, weights, pose, travel_});
  frame_parent_.push_back(k);
  frame_relative_.push_back(Pose2{});
  frame_mount_.push_back(pose);
  if (k > 0) {
    const int prev = k - 1;
    PoseGraphEdge odo;
    odo.from = prev;
    odo.to = k;
    odo.measurement = odometry_since_;
    const Eigen::Matrix3d cov = odometry_cov_ + 1e-12 * Eigen::Matrix3d::Identity();
    odo.information = Turned(cov.inverse(), odometry_since_.yaw);
    if (chain_broken_) odo.information *= 1e-9;
    graph_.AddEdge(odo);
    if (!chain_broken_ && options_.front_end_edges) {
      // The front end's motion from the previous keyframe (at its current graph pose: after an
      // optimization the front end continues from the corrected map).
      PoseGraphEdge e;
      e.from = prev;
      e.to = k;
      e.measurement = Between(graph_.nodes()[size_t(prev)], p);
      const double d = std::hypot(e.measurement.x, e.measurement.y);
      const double st = options_.chain_sigma_floor + options_.chain_sigma_per_m * d;
      const double sy = options_.chain_yaw_sigma_floor + options_.chain_yaw_sigma_per_m * d +
                        options_.chain_yaw_sigma_per_rad * std::abs(e.measurement.yaw);
      e.information =
          Eigen::Vector3d(1.0 / (st * st), 1.0 / (st * st), 1.0 / (sy * sy)).asDiagonal();
      graph_.AddEdge(e);
      step.local_edge = true;
    } else if (!chain_broken_) {
      std::vector<int> local;
      for (int j = std::max(0, k - options_.local_keyframes); j < k; ++j) local.push_back(j);
      const TargetIndex submap = Submap(local);
      if (submap.size() >= 50) {
        const RegistrationResult r = Register(scan, weights, submap, pose, options_.registration);
        std::string why;
        if (Acceptable(r, false, &why)) {
          PoseGraphEdge e;
          e.from = prev;
          e.to = k;
          e.measurement = Between(graph_.nodes()[size_t(prev)], PlanarPart(r.pose));
          e.information = EdgeInformation(r, PlanarPart(r.pose).yaw);
          graph_.AddEdge(e);
          step.local_edge = true;
        } else {
          step.message = "local registration refused: " + why;
        }
      }
    }
  }
  chain_broken_ = false;
  odometry_since_ = Pose2{};
  odometry_cov_.setZero();
  // Loop closure against the keyframes left long ago nearby.
  std::vector<std::pair<double, int>> near;
  for (int j = 0; j < k - options_.local_keyframes; ++j) {
    if (travel_ - keyframes_[size_t(j)].travel < options_.loop_min_travel) break;
    const Pose2& q = graph_.nodes()[size_t(j)];
    const double d = std::hypot(q.x - p.x, q.y - p.y);
    if (d <= options_.loop_radius) near.emplace_back(d, j);
  }
  if (!near.empty()) {
    std::sort(near.begin(), near.end());
    if (int(near.size()) > options_.loop_keyframes) near.resize(size_t(options_.loop_keyframes));
    std::vector<int> ids;
    for (const auto& [d, j] : near) ids.push_back(j);
    std::sort(ids.begin(), ids.end());
    const TargetIndex submap = Submap(ids);
    std::string why;
    if (submap.size() >= 50) {
      const RegistrationResult r = Register(scan, weights, submap, pose, options_.registration);
      const Pose2 found = PlanarPart(r.pose);
      const double moved = std::hypot(found.x - p.x, found.y - p.y);
      const double turned = std::abs(Wrap(found.yaw - p.yaw));
      if (!Acceptable(r, true, &why)) {
        why = "loop closure refused: " + why;
      } else if (moved > options_.loop_max_translation || turned > options_.loop_max_rotation) {
        why = "loop closure refused: moves the pose " + std::to_string(moved) + " m, " +
              std::to_string(turned * 180.0 / M_PI) + " deg";
      } else {
        const int anchor = near.front().second;
        PoseGraphEdge e;
        e.from = anchor;
        e.to = k;
        e.measurement = Between(graph_.nodes()[size_t(anchor)], found);
        e.information = EdgeInformation(r, found.yaw);
        e.robust = true;
        graph_.AddEdge(e);
        ++step.loop_edges;
        ++loop_closures_;
      }
      if (!why.empty()) step.message += (step.message.empty() ? "" : "; ") + why;
    }
  }
  if (step.loop_edges > 0) {
    const std::vector<Pose2> before = graph_.nodes();
    const PoseGraphResult res = graph_.Optimize(options_.optimizer);
    if (!res.solved) {
      for (size_t i = 0; i < before.size(); ++i) graph_.SetNode(int(i), before[i]);
      step.message += (step.message.empty() ? "" : "; ") + std::string("pose graph not solvable");
    } else {
      step.optimized = true;
      for (size_t i = 0; i < before.size(); ++i) {
        step.max_shift = std::max(step.max_shift, std::hypot(graph_.nodes()[i].x - before[i].x,
                                                             graph_.nodes()[i].y - before[i].y));
        step.max_turn =
            std::max(step.max_turn, std::abs(Wrap(graph_.nodes()[i].yaw - before[i].yaw)));
      }
    }
  }
  step.pose = ToIsometry(graph_.nodes()[size_t(k)], pose);
  last_pose_ = step.pose;
  return step;
}

}  // namespace ceilsim::localization
