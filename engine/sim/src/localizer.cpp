#include "localizer.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"
#include "ceilsim/landmarks/landmark_association.h"
#include "ceilsim/landmarks/landmark_pose.h"
#include "ceilsim/localization/motion_prior.h"
#include "ceilsim/localization/range_smoothing.h"
#include "ceilsim/localization/registration_guard.h"
#include "ceilsim/localization/symmetric_eigen3.h"
#include "ceilsim/localization/voxel_downsample.h"
#include "ceilsim/sensor/range_camera.h"

namespace ceilsim {

namespace {

// Each point's voxel key, `key_of(point)` (CellHashTable::kEmpty to skip the point), in fixed
// chunks on 2 threads: a key depends on its point alone, so any thread count gives the same keys.
template <typename KeyOf>
void PointKeys(const std::vector<Eigen::Vector3d>& points, KeyOf key_of,
               std::vector<uint64_t>* keys) {
  keys->resize(points.size());
  parallel::ForEachChunk(points.size(), 4096, 2, [&](size_t, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) (*keys)[i] = key_of(points[i]);
  });
}

// CellHashTable::FindOrInsert behind the previous point's key: neighbouring pixels mostly share
// a voxel, so the last key and its index spare the table most lookups (the same index the table
// would give; `fresh` only when the table inserted).
struct LastKeyLookup {
  uint64_t key = CellHashTable::kEmpty;
  uint32_t at = 0;
  uint32_t FindOrInsert(CellHashTable& table, uint64_t k, uint32_t next, bool* fresh) {
    *fresh = false;
    if (k != key) {
      at = table.FindOrInsert(k, next, fresh);
      key = k;
    }
    return at;
  }
};

}  // namespace

double Localizer::DepthSigma(double depth) const {
  const double dz = std::max(depth, 0.0) - settings_.depth_sigma_c;
  return settings_.depth_sigma_a + settings_.depth_sigma_b * dz * dz;
}

double Localizer::DepthWeight(double depth) const {
  if (!settings_.depth_weighting) return 1.0;
  return std::pow(settings_.residual_sigma / DepthSigma(depth), 2);
}

void Localizer::PrepareSource(const std::vector<Eigen::Vector3d>& body_points,
                              std::vector<Eigen::Vector3d>* source, std::vector<double>* weights,
                              std::vector<Eigen::Vector3d>* normals) const {
  source->clear();
  weights->clear();
  if (normals) normals->clear();
  const bool shape = normals || settings_.max_source_variation > 0.0;
  CellHashTable& slot = scratch_slots_;  // voxel key -> index, in the order first seen
  slot.Clear();
  std::vector<Eigen::Vector3d> first, sum;
  std::vector<int> count;
  // Per voxel, the sum of (b - first)(b - first)^T: about the voxel's first point, which keeps
  // the covariance's few mm^2 clear of rounding at 5 m.
  std::vector<Eigen::Matrix3d> scatter;
  // Each point's voxel key (kEmpty when out of range or not finite); the sums below stay in
  // point order.
  std::vector<uint64_t>& point_keys = scratch_source_keys_;
  PointKeys(
      body_points,
      [&](const Eigen::Vector3d& b) {
        return !(b.norm() <= settings_.max_range) || !b.allFinite()
                   ? CellHashTable::kEmpty
                   : localization::PackedVoxelKey(b, settings_.downsample);
      },
      &point_keys);
  LastKeyLookup lookup;
  for (size_t i = 0; i < body_points.size(); ++i) {
    const uint64_t key = point_keys[i];
    if (key == CellHashTable::kEmpty) continue;
    const Eigen::Vector3d& b = body_points[i];
    bool fresh = false;
    const uint32_t at = lookup.FindOrInsert(slot, key, uint32_t(first.size()), &fresh);
    if (fresh) {
      first.push_back(b);
      sum.push_back(b);
      count.push_back(1);
      if (shape) scatter.push_back(Eigen::Matrix3d::Zero());
    } else {
      sum[at] += b;
      ++count[at];
      if (shape) {
        const Eigen::Vector3d d = b - first[at];
        scatter[at] += d * d.transpose();
      }
    }
  }
  // Per voxel (independent of each other, so split between threads in fixed chunks: the same
  // bytes for any thread count): its point, normal, and whether it is kept.
  const size_t voxels = first.size();
  std::vector<Eigen::Vector3d> point(voxels), normal(voxels, Eigen::Vector3d::Zero());
  std::vector<uint8_t> keep(voxels, 1);
  constexpr size_t kChunk = 512;
  const int chunks = int((voxels + kChunk - 1) / kChunk);
  ParallelFor(chunks, std::min(2, std::max(chunks, 1)), [&](int c) {
    for (size_t i = size_t(c) * kChunk; i < std::min(voxels, size_t(c + 1) * kChunk); ++i) {
      const double n = double(count[i]);
      const Eigen::Vector3d mean = sum[i] / n;
      point[i] = settings_.source_centroids ? mean : first[i];
      if (!shape || count[i] < 5) continue;
      const Eigen::Vector3d m = mean - first[i];
      const localization::SymmetricEigen3 es =
          localization::SmallestEigen(scatter[i] / n - m * m.transpose());
      const Eigen::Vector3d l = es.values.cwiseMax(0.0);  // ascending
      const double total = l.sum();
      if (!(total > 0.0)) continue;
      // Surface variation less what the sensor's noise alone spreads along the normal.
      const double sigma = DepthSigma(mean.x());
      const double variation = std::max(0.0, l(0) - sigma * sigma) / total;
      if (settings_.max_source_variation > 0.0 && variation > settings_.max_source_variation) {
        keep[i] = 0;  // a crease or a corner: its centroid lies on no surface
        continue;
      }
      // A normal only where the points clearly form a sheet. (Also asking for a spread in
      // two directions, l1 > 0.05 l2, against lines of points: ATE 0.0107 m against
      // 0.0102 m over six tour seeds, dropped.)
      if (l(0) < 0.25 * l(1)) normal[i] = es.smallest_vector;
    }
  });
  for (size_t i = 0; i < voxels; ++i) {
    if (!keep[i]) continue;
    source->push_back(point[i]);
    weights->push_back(DepthWeight(point[i].x()));
    if (normals) normals->push_back(normal[i]);
  }
}

localization::RangeSmoothingOptions Localizer::SmoothingOptions(double focal_px) const {
  localization::RangeSmoothingOptions o;
  // The radius is an angle: the same patch of the scene at any resolution.
  o.radius_px = int(std::min(50L, std::lround(Deg2Rad(settings_.smooth_radius_deg) * focal_px)));
  o.tolerance_steps = settings_.smooth_tolerance_steps;
  o.quant_coefficient = settings_.depth_quant_coefficient;
  o.sigma_a = settings_.depth_sigma_a;
  o.sigma_b = settings_.depth_sigma_b;
  o.sigma_c = settings_.depth_sigma_c;
  return o;
}

std::vector<Eigen::Vector3d> Localizer::RegistrationPoints(const Measurement& m) const {
  // Only ICP (and the pose graph, which runs with it) uses them: spare the other modes the
  // smoothing and edge filtering of every frame.
  if (settings_.mode != LocalizationMode::kIcp && settings_.mode != LocalizationMode::kBoth)
    return {};
  const localization::RangeSmoothingOptions smoothing = SmoothingOptions(m.intrinsics.Focal());
  const ImageF smoothed =
      smoothing.radius_px > 0 ? localization::SmoothRange(m.range, smoothing) : ImageF();
  const ImageF& range = smoothing.radius_px > 0 ? smoothed : m.range;
  // The unit rays kept for these intrinsics (the same vectors CameraIntrinsics::UnitRay gives,
  // so the same points as BackProject).
  const std::vector<Eigen::Vector3d>& rays = rays_.Rays(m.intrinsics);
  if (rays.size() != range.data.size())  // an image of another size than the intrinsics'
    throw InputError("localization: a " + std::to_string(range.width) + " x " +
                     std::to_string(range.height) + " range image for " +
                     std::to_string(m.intrinsics.width) + " x " +
                     std::to_string(m.intrinsics.height) + " intrinsics");
  const int margin = settings_.edge_margin_px;
  std::vector<Eigen::Vector3d> out;
  out.reserve(range.data.size());
  if (margin < 0) {
    for (size_t i = 0; i < range.data.size(); ++i)
      if (range.data[i] > 0.0f) out.push_back(double(range.data[i]) * rays[i]);
    return out;
  }
  // Depth discontinuities: neighbouring valid pixels whose ranges differ by more than
  // max(0.05 m, 3 % of the range). Pixels within `margin` of one carry the sensor's edge
  // artefacts (flying pixels, lateral jitter) and view-dependent silhouettes: dropped.
  const int W = m.range.width, H = m.range.height;
  const float* raw = m.range.data.data();
  std::vector<uint8_t> edge(size_t(W) * H, 0);
  auto jump = [&](float a, float b) {
    return a > 0.0f && b > 0.0f && std::abs(a - b) > std::max(0.05f, 0.03f * std::min(a, b));
  };
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u) {
      const size_t i = size_t(row) * W + u;
      const float r = raw[i];
      if (u + 1 < W && jump(r, raw[i + 1])) edge[i] = edge[i + 1] = 1;
      if (row + 1 < H && jump(r, raw[i + size_t(W)])) edge[i] = edge[i + size_t(W)] = 1;
    }
  // Dilate by `margin` (separable: rows, then columns).
  std::vector<uint8_t> tmp(edge.size(), 0);
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u)
      if (edge[size_t(row) * W + u])
        for (int d = std::max(0, u - margin); d <= std::min(W - 1, u + margin); ++d)
          tmp[size_t(row) * W + d] = 1;
  std::fill(edge.begin(), edge.end(), 0);
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u)
      if (tmp[size_t(row) * W + u])
        for (int d = std::max(0, row - margin); d <= std::min(H - 1, row + margin); ++d)
          edge[size_t(d) * W + u] = 1;
  // The valid pixels of the smoothed image away from every edge, back-projected in pixel order.
  for (size_t i = 0; i < range.data.size(); ++i)
    if (range.data[i] > 0.0f && !edge[i]) out.push_back(double(range.data[i]) * rays[i]);
  return out;
}

Localizer::Localizer(const LocalizationSettings& settings)
    : settings_(settings), target_([&] {
        localization::VoxelTargetOptions o;
        o.normal_neighbours = settings.normal_neighbours;
        o.project_to_surface = settings.project_to_surface;
        o.max_surface_variation = settings.max_surface_variation;
        o.crease_noise_factor = settings.crease_noise_factor;
        o.search_cell = 3.0 * settings.map_voxel;
        o.refresh_growth = settings.target_refresh_growth;
        o.update_every = settings.target_update_every;
        return o;
      }()) {
  if (settings_.frame_to_frame) {
    localization::FrameToFrameOptions o;
    o.registration.method = settings_.point_to_plane ? localization::IcpMethod::kPointToPlane
                                                     : localization::IcpMethod::kPointToPoint;
    o.source_voxel = settings_.downsample;
    o.guard.min_fitness = settings_.min_fitness;
    o.guard.max_inlier_rmse = settings_.max_rmse;
    f2f_ = std::make_unique<localization::FrameToFrame>(o);
  }
  SmoothingOptions(0.0).Validate("localization");
  const bool icp =
      settings_.mode == LocalizationMode::kIcp || settings_.mode == LocalizationMode::kBoth;
  if (settings_.pose_graph && icp && !settings_.frame_to_frame) {
    localization::KeyframeGraphOptions o;
    o.keyframe_distance = settings_.keyframe_distance;
    o.front_end_edges = settings_.front_end_edges;
    o.keyframe_turn = settings_.keyframe_turn;
    o.loop_min_travel = settings_.loop_min_travel;
    o.loop_radius = settings_.loop_radius;
    o.information_share = settings_.scan_information_share;
    o.residual_sigma = settings_.residual_sigma;
    o.registration.method = settings_.point_to_plane ? localization::IcpMethod::kPointToPlane
                                                     : localization::IcpMethod::kPointToPoint;
    o.registration.planar = settings_.planar;
    o.registration.degeneracy_threshold = settings_.degeneracy_threshold;
    o.registration.convergence.max_correspondence_distance = settings_.max_correspondence;
    o.target.normal_neighbours = settings_.normal_neighbours;
    o.target.project_to_surface = settings_.project_to_surface;
    o.target.max_surface_variation = settings_.max_surface_variation;
    o.odometry = MotionBelief();
    graph_ = std::make_unique<localization::KeyframeGraph>(o);
  }
}

double Localizer::YawDrift() const {
  // Minus the mean correction per metre, shrunk towards 0 by yaw_drift_prior_m of evidence.
  return -drift_correction_ / (drift_distance_ + settings_.yaw_drift_prior_m);
}

double Localizer::RmseLimit(const std::vector<Eigen::Vector3d>& source) const {
  std::vector<double> sigmas;
  sigmas.reserve(source.size());
  for (const Eigen::Vector3d& p : source) sigmas.push_back(DepthSigma(p.x()));
  return localization::NoiseAwareRmseLimit(settings_.max_rmse, settings_.rmse_noise_sigmas, sigmas);
}

localization::MotionNoiseBelief Localizer::MotionBelief() const {
  localization::MotionNoiseBelief n;
  n.distance_sigma = settings_.motion_distance_sigma;
  n.turn_sigma = settings_.motion_turn_sigma;
  n.yaw_per_m = settings_.motion_yaw_per_m;
  return n;
}

Eigen::Matrix3d Localizer::PredictCovariance(const Eigen::Isometry3d& to) const {
  if (!has_previous_final_) return Eigen::Matrix3d::Zero();  // the start is known
  return localization::PropagateCovariance(cov_, previous_final_, to, MotionBelief());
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
  const localization::RegistrationTarget* target = &target_;
  if (fused_map_) {
    surfel_target_.Update(*fused_map_, pose->translation(), settings_.max_range + 1.0);
    target = &surfel_target_;
  }
  if (target->size() < 50) return rep;  // nothing to register against yet
  rep.attempted = true;
  if (!has_prediction_) {  // in mode "both" the landmark step recorded it
    last_prediction_ = *pose;
    has_prediction_ = true;
  }
  // Yaw drift calibration: the prediction turned by the learned drift over this step's
  // distance (about the sensor), before anything else sees it.
  const Eigen::Isometry3d raw_prediction = *pose;
  double step_distance = 0.0, step_turn = 0.0;
  if (has_previous_final_) {
    step_distance = (pose->translation() - previous_final_.translation()).head<2>().norm();
    const Eigen::Matrix3d rel = previous_final_.linear().transpose() * pose->linear();
    step_turn = std::abs(std::atan2(rel(1, 0), rel(0, 0)));
  }
  if (settings_.calibrate_yaw_drift && step_distance > 0.0)
    pose->linear() = Eigen::AngleAxisd(-YawDrift() * step_distance, Eigen::Vector3d::UnitZ())
                         .toRotationMatrix() *
                     pose->linear();
  if (settings_.calibrate_yaw_drift && step_distance > 0.0)  // the graph's odometry too
    last_prediction_.linear() =
        Eigen::AngleAxisd(-YawDrift() * step_distance, Eigen::Vector3d::UnitZ())
            .toRotationMatrix() *
        last_prediction_.linear();
  std::vector<Eigen::Vector3d> source, normals;
  std::vector<double> weights;
  // Normals only for the check, which only point-to-plane pairs make.
  PrepareSource(body_points, &source, &weights,
                settings_.max_normal_angle > 0.0 && settings_.point_to_plane ? &normals : nullptr);
  if (source.size() < 10) {
    rep.message = "too few points within " + std::to_string(settings_.max_range) + " m to register";
    return rep;
  }
  localization::RegistrationOptions o;
  o.method = settings_.point_to_plane ? localization::IcpMethod::kPointToPlane
                                      : localization::IcpMethod::kPointToPoint;
  o.convergence.max_correspondence_distance = settings_.max_correspondence;
  // The guard's fitness and RMSE from the converged pass's pairs: one correspondence pass a
  // frame less (docs/localization.md "The localize step's cost, part 2"). A looser stop (0.1 mm,
  // 2e-5 rad) saved another pass and kept the tour's ATE, but the explorer's lost check then
  // missed an odometry slip (explore_lost_tests, AnOdometryFaultIsDetectedAndRelocalized): not
  // kept.
  o.converged_pairs_as_final = true;
  // Point residuals are not independent (the map and the scan share systematic errors), so the
  // scan counts as prior_effective_points independent measurements against the prior.
  const double n_eff = settings_.prior_effective_points > 0
                           ? double(source.size()) / settings_.prior_effective_points
                           : 1.0;
  const double wt =
      n_eff * std::pow(settings_.residual_sigma / settings_.prior_sigma_translation, 2);
  const double wr = n_eff * std::pow(settings_.residual_sigma / settings_.prior_sigma_rotation, 2);
  o.planar = settings_.planar;  // z, roll, pitch held at the mount's values
  o.prior_weight << wt, wt, wt, wr, wr, wr;
  o.degeneracy_threshold = settings_.degeneracy_threshold;
  o.max_normal_angle = settings_.max_normal_angle;
  // Motion prior: in the objective's units (a weight-1 point's squared residual, whose
  // information is share / residual_sigma^2) the prior's information is
  // residual_sigma^2 / share * P^-1 over x, y, yaw (indices 0, 1, 5).
  const Eigen::Matrix3d P = PredictCovariance(*pose) + 1e-10 * Eigen::Matrix3d::Identity();
  const double unit = std::pow(settings_.residual_sigma, 2) / settings_.scan_information_share;
  const int idx[3] = {0, 1, 5};
  if (settings_.motion_prior) {
    const Eigen::Matrix3d L = unit * P.inverse();
    o.prior_information.setZero();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) o.prior_information(idx[a], idx[b]) = 0.5 * (L(a, b) + L(b, a));
    o.prior_information(2, 2) = wt, o.prior_information(3, 3) = wr, o.prior_information(4, 4) = wr;
  }
  const localization::RegistrationResult r =
      localization::Register(source, weights, normals, *target, *pose, o);
  localization::RegistrationGuardOptions g;
  g.min_fitness = settings_.min_fitness;
  g.max_inlier_rmse = RmseLimit(source);
  const localization::GuardVerdict v = localization::CheckRegistration(r, g);
  rep.fitness = r.fitness;
  rep.rmse = r.inlier_rmse;
  rep.iterations = r.iterations;
  rep.information_min = r.information_eigenvalues.size() ? r.information_eigenvalues(0) : 0.0;
  rep.degenerate = r.degenerate_directions;
  rep.accepted = v.accepted;
  rep.message = v.accepted ? "" : "registration refused: " + v.reason + "; keeping odometry";
  // The information the scan gave over x, y, yaw (for the covariance below): all of it, or
  // the yaw's alone when the gate held the position (gate_keeps_yaw).
  Eigen::Matrix3d scan_information;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) scan_information(a, b) = r.information(idx[a], idx[b]) / unit;
  Eigen::Isometry3d corrected = r.pose;
  if (v.accepted && settings_.motion_prior && settings_.max_correction_sigmas > 0.0 &&
      has_previous_final_) {
    // The odometry gate (scenario.h): the correction from the prediction against the prior.
    const Eigen::Matrix3d rel = r.pose.linear() * pose->linear().transpose();
    const Eigen::Vector3d d((r.pose.translation() - pose->translation()).x(),
                            (r.pose.translation() - pose->translation()).y(),
                            std::atan2(rel(1, 0), rel(0, 0)));
    // Position (the x, y marginal) and yaw apart: a scan sliding along a corridor moves the
    // position, a turn's own yaw error is what the scan must be free to correct.
    const Eigen::Vector2d dp = d.head<2>();
    const double m = std::sqrt(std::max(0.0, dp.dot(P.topLeftCorner<2, 2>().ldlt().solve(dp))));
    const double my = std::abs(d.z()) / std::sqrt(std::max(P(2, 2), 1e-20));
    const double k = settings_.max_correction_sigmas;
    rep.correction_m = dp.norm();
    rep.correction_yaw = d.z();
    rep.correction_sigmas = m;
    const bool position_refused = m > k && dp.norm() > settings_.correction_floor_m;
    if (position_refused || (my > k && std::abs(d.z()) > settings_.correction_floor_rad)) {
      rep.accepted = false;
      rep.gated = position_refused;
      char why[160];
      std::snprintf(why, sizeof why,
                    "registration refused: it moves the odometry prediction %.3f m %.2f deg, "
                    "%.1f / %.1f sigma; keeping odometry",
                    dp.norm(), Rad2Deg(d.z()), m, my);
      rep.message = why;
    }
    // Only from a registration the scan fully constrained: where it left directions to
    // odometry (a lone wall, a view of floor), its yaw is no evidence either (corpus office,
    // seed 1, step 1192: two directions degenerate, the held yaw 15.6 deg off).
    if (position_refused && settings_.gate_keeps_yaw && r.degenerate_directions == 0 &&
        !(my > k && std::abs(d.z()) > settings_.correction_floor_rad)) {
      // The position stays the prediction's; the yaw is the scan's, registered again with the
      // position held there (a stiff prior on x and y alone): the yaw that explains the scan
      // from where odometry says the robot is, not the yaw of the slid pose.
      localization::RegistrationOptions held = o;
      const double stiff = 1e9 * std::max(1.0, o.prior_information.cwiseAbs().maxCoeff());
      for (int a : {0, 1})
        for (int b = 0; b < 6; ++b)
          held.prior_information(a, b) = held.prior_information(b, a) = 0.0;
      held.prior_information(0, 0) = held.prior_information(1, 1) = stiff;
      held.prior_information(5, 5) = o.prior_information(5, 5);
      // The degeneracy-aware update would hold directions that mix the position with the yaw
      // (a wall's along direction and the yaw, say) at the prediction, and with the position
      // held that holds the yaw: off; the yaw's own information decides.
      held.degeneracy_threshold = 0.0;
      const localization::RegistrationResult y =
          localization::Register(source, weights, normals, *target, *pose, held);
      const localization::GuardVerdict vy = localization::CheckRegistration(y, g);
      // The scan's agreement: the share of its points within 3 residual sigmas of the map at
      // the prediction and at the prediction turned to that yaw. The yaw is taken only when it
      // explains gate_yaw_agreement more of the scan (a registration that slid to a wrong
      // minimum turns the scan away from the map: corridor and rooms plans, seed 1).
      Eigen::Isometry3d held_pose = *pose;
      held_pose.linear() = y.pose.linear();
      const double tight = 3.0 * settings_.residual_sigma;
      const double fit_pred =
          localization::EvaluateRegistration(source, *target, *pose, tight).fitness;
      const double fit_held =
          localization::EvaluateRegistration(source, *target, held_pose, tight).fitness;
      // And the yaw must be the refused registration's own, within gate_yaw_consistency:
      // holding the position may move the minimum a little, not to another one.
      const Eigen::Matrix3d ry = y.pose.linear() * pose->linear().transpose();
      const double held_yaw = std::atan2(ry(1, 0), ry(0, 0));
      if (vy.accepted && fit_held >= fit_pred + settings_.gate_yaw_agreement &&
          std::abs(WrapAngle(held_yaw - d.z())) <= settings_.gate_yaw_consistency_rad) {
        corrected = *pose;
        corrected.linear() = y.pose.linear();
        rep.accepted = true;
        rep.fitness = y.fitness;
        rep.rmse = y.inlier_rmse;
        char why[300];
        std::snprintf(why, sizeof why,
                      "position refused: the registration moves the odometry prediction %.3f "
                      "m, %.1f sigma; its yaw with the position held taken (%.2f deg: %.0f %% of "
                      "the scan within %.0f mm, %.0f %% at the prediction)",
                      dp.norm(), m, Rad2Deg(held_yaw), 100.0 * fit_held, 1000.0 * tight,
                      100.0 * fit_pred);
        rep.message = why;
        scan_information.setZero();
        scan_information(2, 2) = y.information(5, 5) / unit;
      }
    }
  }
  if (rep.accepted) *pose = corrected;
  // Drive steps (no turn) whose yaw the scan fixed teach the drift: the whole correction of
  // the raw odometry's yaw per metre driven. Turns add their own random error: left out.
  if (settings_.calibrate_yaw_drift && rep.accepted && step_distance > 0.02 &&
      step_turn < Deg2Rad(0.5)) {
    const Eigen::Matrix3d c = raw_prediction.linear().transpose() * pose->linear();
    drift_correction_ += std::atan2(c(1, 0), c(0, 0));
    drift_distance_ += step_distance;
  }
  rep.yaw_drift = YawDrift();
  // The estimate's covariance after the step: the prediction's, less what the scan told.
  Eigen::Matrix3d post = P;
  if (rep.accepted) post = localization::FuseInformation(P, scan_information);
  cov_ = post;
  cov_updated_ = true;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(post.topLeftCorner<2, 2>());
  rep.position_sigma = std::sqrt(std::max(0.0, es.eigenvalues()(1)));
  rep.yaw_sigma = std::sqrt(std::max(0.0, post(2, 2)));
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

std::vector<Landmark> Localizer::Detect(const Measurement& m, const Eigen::Isometry3d& pose,
                                        int threads) {
  DetectorOptions o = DetectorFor(pose);
  o.threads = threads;
  return DetectLandmarks(m, o);
}

LocalizationReport Localizer::CorrectWithLandmarks(const Measurement& m, Eigen::Isometry3d* pose) {
  LocalizationReport rep;
  last_prediction_ = *pose;  // the odometry's, before the landmark fit moves it
  has_prediction_ = true;
  current_landmarks_ = DetectLandmarks(m, DetectorFor(*pose));
  if (!has_previous_final_ || previous_landmarks_.empty() || current_landmarks_.empty()) return rep;
  rep.attempted = true;
  // Predicted motion T(current <- previous) from odometry.
  const Eigen::Isometry3d predicted = pose->inverse() * previous_final_;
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
  Eigen::Isometry3d corrected = previous_final_ * r.transform.inverse();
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
  // Frames that did not register (no target yet, too few points, another mode) carry the
  // covariance through their motion.
  if (!cov_updated_ && has_previous_final_) cov_ = PredictCovariance(final_pose);
  cov_updated_ = false;
  has_prediction_ = false;  // BackEnd (when called) came before
  previous_landmarks_ = current_landmarks_;
  previous_final_ = final_pose;
  has_previous_final_ = true;
  ++landmark_frame_;
}

localization::KeyframeStep Localizer::BackEnd(const std::vector<Eigen::Vector3d>& body_points,
                                              const Eigen::Isometry3d& pose) {
  const Eigen::Isometry3d prediction = has_prediction_ ? last_prediction_ : pose;
  has_prediction_ = false;
  if (!graph_) return {};
  std::vector<Eigen::Vector3d> source;
  std::vector<double> weights;
  PrepareSource(body_points, &source, &weights);
  localization::KeyframeStep step = graph_->AddFrame(source, weights, pose, prediction);
  // A keyframe's turn moves its far points by the turn times the registration range.
  if (step.optimized &&
      step.max_shift + step.max_turn * settings_.max_range > settings_.rebuild_shift)
    rebuild_pending_ = true;
  return step;
}

void Localizer::Accumulate(const FrameCells& cells, const Eigen::Isometry3d& T,
                           const std::vector<uint64_t>* keys) {
  // Each voxel's observation weighs by the inverse depth variance at the frame centroid's depth
  // times its point count (a weight from each noisy point's own depth would favour points
  // measured too near). The crease test's noise: a noisy surface's voxel centroids scatter
  // about as far as its single points do (a voxel averages only the points that fell into it),
  // so each target point carries the sensor model's variance at the depths it was seen from
  // (harmonic mean), times crease_noise_factor (VoxelTargetOptions).
  std::vector<localization::VoxelObservation> obs(cells.centroids.size());
  for (size_t i = 0; i < cells.centroids.size(); ++i) {
    const Eigen::Vector3d& c = cells.centroids[i];
    localization::VoxelObservation& o = obs[i];
    o.point = T * c;
    o.key = keys ? (*keys)[i] : localization::PackedVoxelKey(o.point, settings_.map_voxel);
    o.count = double(cells.counts[i]);
    o.weight = DepthWeight(c.x()) * o.count;
    o.noise_variance = std::pow(DepthSigma(c.x()), 2);
  }
  target_.Integrate(obs);
}

void Localizer::RebuildTarget() {
  // Every stored frame again, at the pose the graph gives it now (one centroid per frame and
  // voxel goes where the centroid falls: a point near a voxel face may change voxel).
  target_.Clear();
  for (size_t f = 0; f < stored_frames_.size(); ++f)
    Accumulate(stored_frames_[f], graph_->FramePose(f));
}

void Localizer::AddToMap(const std::vector<Eigen::Vector3d>& body_points,
                         const Eigen::Isometry3d& T) {
  if (f2f_) return;
  if (settings_.mode != LocalizationMode::kIcp && settings_.mode != LocalizationMode::kBoth) return;
  if (rebuild_pending_) {
    RebuildTarget();
    rebuild_pending_ = false;
  }
  // The frame's points per map voxel, averaged first.
  CellHashTable& frame_slot = scratch_slots_;
  frame_slot.Clear();
  FrameCells cells;
  std::vector<uint64_t> keys;
  // Each point's map voxel key (kEmpty beyond max_range); the sums below stay in point order.
  std::vector<uint64_t>& point_keys = scratch_keys_;
  PointKeys(
      body_points,
      [&](const Eigen::Vector3d& b) {
        return b.norm() <= settings_.max_range
                   ? localization::PackedVoxelKey(T * b, settings_.map_voxel)
                   : CellHashTable::kEmpty;
      },
      &point_keys);
  LastKeyLookup lookup;
  for (size_t i = 0; i < body_points.size(); ++i) {
    const uint64_t key = point_keys[i];
    if (key == CellHashTable::kEmpty) continue;
    const Eigen::Vector3d& b = body_points[i];
    bool fresh = false;
    const uint32_t at =
        lookup.FindOrInsert(frame_slot, key, uint32_t(cells.centroids.size()), &fresh);
    if (fresh) {
      cells.centroids.emplace_back(Eigen::Vector3d::Zero());
      cells.counts.push_back(0);
      keys.push_back(key);
    }
    cells.centroids[at] += b;
    ++cells.counts[at];
  }
  for (size_t i = 0; i < cells.centroids.size(); ++i) cells.centroids[i] /= double(cells.counts[i]);
  Accumulate(cells, T, &keys);
  if (graph_) stored_frames_.push_back(std::move(cells));
}

}  // namespace ceilsim
