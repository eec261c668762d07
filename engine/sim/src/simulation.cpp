#include "ceilsim/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

#include "ceilsim/core/error.h"
#include "ceilsim/core/unit_ray_table.h"
#include "ceilsim/eval/landmark_score.h"
#include "ceilsim/eval/map_score.h"
#include "ceilsim/eval/seen_surface.h"
#include "ceilsim/eval/true_corners.h"
#include "ceilsim/eval/visible_corners.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"
#include "localizer.h"
#include "scoring_queue.h"

namespace ceilsim {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

// Ground-truth bookkeeping the robot never sees: the true surface points seen so far, one per
// voxel of side r, for the completeness score.
struct Simulation::Impl {
  // The first true surface point seen in each voxel of side map.threshold, in the order they
  // were first seen (deterministic); made at the first frame after Init or ResetMap.
  std::unique_ptr<eval::SeenSurface> seen;
  // map.method report: packed voxel key (side map.threshold) -> the nearest range inserted
  // there (float bits), for the accuracy by range band.
  CellHashTable report_range;
  // The camera's unit rays, one per pixel (row-major), for the intrinsics they were made for.
  std::vector<Eigen::Vector3d> rays;
  CameraIntrinsics rays_for;
  UnitRayTable backproject_rays;          // the step's back-projection (Measure)
  std::vector<eval::TrueCorner> corners;  // the world's true corners
  LandmarkTotals landmarks;
  // Scoring beside the next step (OverlapScoring): the queue, the detections of the last
  // scored frame (what last_landmarks() shows then) and each finished frame's scoring time.
  std::unique_ptr<ScoringQueue> queue;
  int scoring_nice = 0;
  std::vector<Landmark> scored_landmarks;
  std::mutex timings_mutex;
  std::vector<std::pair<size_t, double>> scoring_ms;  // (frames_ index, ms), in frame order

  // What the scoring of one frame needs, copied, so that it can run beside the next step.
  struct ScoreInput {
    Pose true_pose;
    Eigen::Isometry3d estimate;  // T(world <- camera body) the robot inserted the frame at
    CameraOptions camera;        // the frame's, `threads` as the scoring should use
    double voxel = 0.0;          // map.threshold: the seen-surface voxel
    ImageF range;                // the robot's own (noisy) image
    bool score_landmarks = false;
    bool detect = false;              // detect here (else `landmarks` are the step's)
    std::vector<Landmark> landmarks;  // body frame
  };
  // The noiseless view, the seen-surface record and (every landmark_score_every frames) the
  // landmark score of one frame; returns the detections scored (body frame).
  void Score(const World& world, ScoreInput& in);
  void RecordSeenSurface(const World& world, const Pose& true_pose, const ImageF& exact,
                         const CameraIntrinsics& K, double r, int threads);
  void ScoreLandmarks(const Pose& true_pose, const ImageF& exact, const CameraIntrinsics& K,
                      const std::vector<Landmark>& landmarks);
};

Simulation::Simulation(const Scenario& scenario)
    : Simulation(scenario, LoadWorldOrDefault(scenario.world)) {}

Simulation::Simulation(const Scenario& scenario, World world)
    : scenario_(scenario), world_(std::make_unique<World>(std::move(world))) {
  Init();
}

Simulation::~Simulation() {
  if (impl_) impl_->queue.reset();  // waits for the scoring jobs: they read *world_
}
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::Init() {
  const bool overlap = impl_ && impl_->queue;
  const int nice = impl_ ? impl_->scoring_nice : 0;
  if (impl_) FinishScoring();
  scenario_.Validate();
  if (scenario_.tour && scenario_.world != "default")
    throw InputError(scenario_.source +
                     ": trajectory 'tour' is the default world's tour; give "
                     "'trajectory' as a list of motions for world " +
                     scenario_.world);
  if (!DiscFree(scenario_.start.x, scenario_.start.y))
    throw InputError(scenario_.source + ".robot.start = " + std::to_string(scenario_.start.x) +
                     "," + std::to_string(scenario_.start.y) +
                     " is not free for a robot of radius " +
                     std::to_string(scenario_.robot_radius) + " m");
  map_ = std::make_unique<PointMap>(ResolvedMapOptions(scenario_));
  impl_ = std::make_unique<Impl>();
  impl_->scoring_nice = nice;
  if (overlap) impl_->queue = std::make_unique<ScoringQueue>(kScoringDepth, nice);
  localizer_ = std::make_unique<Localizer>(scenario_.localization);
  if (scenario_.localization.icp_target_fused) localizer_->SetFusedMap(&map_->surfels());
  impl_->corners = eval::ExtractTrueCorners(*world_);
  truth_ = odometry_only_ = scenario_.start;
  robot_ = Robot(scenario_.start, scenario_.sensor_height, scenario_.sensor_pitch);
  odometry_rng_ = Rng(scenario_.odometry.seed, 0x0D0);
  script_ = scenario_.tour ? DefaultTour(scenario_)
                           : SplitMotions(scenario_.motions, scenario_.max_step_distance,
                                          scenario_.max_step_turn);
  script_pos_ = 0;
  frames_.clear();
  true_trail_ = {truth_};
  estimate_trail_ = {robot_.Estimate()};
  last_ = Measurement{};
  last_points_world_.clear();
  bumps_ = 0;
  distance_ = 0.0;
  frame_counter_ = 0;
  graph_records_.clear();
  odometry_delta_ = {};
  bumped_since_frame_ = false;
  open_frame_ = false;
  open_body_.clear();
}

bool Simulation::DiscFree(double x, double y) const {
  const World& w = *world_;
  const double r = scenario_.robot_radius;
  const Eigen::Vector2i lo = w.CellOf(x - r, y - r), hi = w.CellOf(x + r, y + r);
  for (int iy = lo.y(); iy <= hi.y(); ++iy)
    for (int ix = lo.x(); ix <= hi.x(); ++ix) {
      if (!w.IsWall(ix, iy)) continue;
      const Eigen::Vector2d a = w.CellMin(ix, iy), b = a + Eigen::Vector2d(w.scale, w.scale);
      const double ex = std::max({a.x() - x, 0.0, x - b.x()});
      const double ey = std::max({a.y() - y, 0.0, y - b.y()});
      if (ex * ex + ey * ey < r * r) return false;
    }
  for (const VoxelObject& o : w.objects) {  // objects on the floor block the base
    const Eigen::Vector3d a = o.position, b = o.Max();
    const double ex = std::max({a.x() - x, 0.0, x - b.x()});
    const double ey = std::max({a.y() - y, 0.0, y - b.y()});
    if (ex * ex + ey * ey < r * r) return false;
  }
  return true;
}

double Simulation::FreeDistance(const PlanarPose& from, double distance) const {
  // Samples the straight path finely (a quarter cell) and returns how far the disc gets.
  const double total = std::abs(distance), dir = distance < 0 ? -1.0 : 1.0;
  const double step = std::min(0.01, world_->scale / 4.0);
  double reached = 0.0;
  for (double s = step;; s += step) {
    const double d = std::min(s, total);
    const PlanarPose p = Compose(from, dir * d, 0.0);
    if (!DiscFree(p.x, p.y)) return reached;
    reached = d;
    if (d >= total) return total;
  }
}

bool Simulation::Drive(double metres) {
  const double free = FreeDistance(truth_, metres);
  const bool bumped = free + 1e-12 < std::abs(metres);
  const double actual = metres < 0 ? -free : free;
  truth_ = Compose(truth_, actual, 0.0);
  const OdometryReading reading =
      CorruptOdometry({actual, 0.0, bumped}, scenario_.odometry, odometry_rng_);
  robot_.ApplyOdometry(reading);
  odometry_only_ = Compose(odometry_only_, reading.distance, reading.turn);
  odometry_delta_ = Compose(odometry_delta_, reading.distance, reading.turn);
  bumped_since_frame_ = bumped_since_frame_ || reading.bumped;
  distance_ += free;
  bumps_ += bumped;
  true_trail_.push_back(truth_);
  estimate_trail_.push_back(robot_.Estimate());
  return !bumped;
}

bool Simulation::Turn(double radians) {
  truth_ = Compose(truth_, 0.0, radians);
  const OdometryReading reading =
      CorruptOdometry({0.0, radians, false}, scenario_.odometry, odometry_rng_);
  robot_.ApplyOdometry(reading);
  odometry_only_ = Compose(odometry_only_, reading.distance, reading.turn);
  odometry_delta_ = Compose(odometry_delta_, reading.distance, reading.turn);
  bumped_since_frame_ = bumped_since_frame_ || reading.bumped;
  return true;
}

void Simulation::SetSensorHeight(double z) {
  if (!(z > world_->floor_max && z < world_->ceiling))
    throw InputError("sensor height " + std::to_string(z) + " m is not between the floor (" +
                     std::to_string(world_->floor_max) + ") and the ceiling (" +
                     std::to_string(world_->ceiling) + ")");
  robot_.SetSensorHeight(z);
}

void Simulation::SetSensorPitch(double pitch) {
  if (!(std::abs(pitch) <= kPi / 2))
    throw InputError("sensor pitch " + std::to_string(Rad2Deg(pitch)) +
                     " deg is outside [-90, 90]");
  robot_.SetSensorPitch(pitch);
}

void Simulation::Kidnap(const PlanarPose& p) {
  if (!DiscFree(p.x, p.y))
    throw InputError("kidnap: " + std::to_string(p.x) + "," + std::to_string(p.y) +
                     " is not free for the robot");
  truth_ = p;
  true_trail_.push_back(truth_);
}

void Simulation::InjectOdometryError(double dx, double dy, double dyaw) {
  PlanarPose e = robot_.Estimate();
  e.x += dx;
  e.y += dy;
  e.yaw = WrapAngle(e.yaw + dyaw);
  robot_.SetEstimate(e);
  estimate_trail_.push_back(e);
}

Pose Simulation::TrueCameraPose() const {
  Pose p;
  p.position = {truth_.x, truth_.y, robot_.SensorHeight()};
  p.yaw = truth_.yaw;
  p.pitch = robot_.SensorPitch();
  return p;
}

const FrameRecord& Simulation::Measure() {
  FinishFrame();
  const bool external = scenario_.localization.mode == LocalizationMode::kExternal;
  FrameRecord rec;
  rec.index = int(frames_.size());
  rec.timestamp = rec.index / scenario_.steps_per_second;
  const auto t0 = Clock::now();
  const Pose true_pose = TrueCameraPose();
  last_.intrinsics = scenario_.camera.intrinsics;
  last_.range = RenderRange(*world_, true_pose, scenario_.camera, frame_counter_);
  const auto t1 = Clock::now();
  std::vector<Eigen::Vector3d> body = BackProject(last_, impl_->backproject_rays);
  const auto t2 = Clock::now();
  const std::vector<Eigen::Vector3d> registration_points = localizer_->RegistrationPoints(last_);
  rec.localization = Localize(registration_points);
  const auto t3 = Clock::now();
  Eigen::Isometry3d T = robot_.EstimatedCameraPose().ToIsometry();
  double target_ms = 0.0;
  if (!mapping_paused_ && !external && localizer_->has_pose_graph()) {
    const localization::KeyframeStep step = localizer_->BackEnd(registration_points, T);
    graph_records_.push_back(frames_.size());
    if (step.optimized) {
      robot_.SetEstimateFromCamera(step.pose);
      T = robot_.EstimatedCameraPose().ToIsometry();
      // Every earlier frame's estimate follows its keyframe.
      for (size_t g = 0; g + 1 < graph_records_.size(); ++g)
        frames_[graph_records_[g]].estimate =
            Pose::FromIsometry(localizer_->pose_graph()->FramePose(g));
    }
    if (!step.message.empty()) {
      if (!rec.localization.message.empty()) rec.localization.message += "; ";
      rec.localization.message += step.message;
    }
  }
  double map_ms = 0.0;
  if (!mapping_paused_ && !external) {
    const auto m0 = Clock::now();
    map_->InsertFrame(body, T, last_.intrinsics);
    const auto m1 = Clock::now();
    map_ms = Ms(m0, m1);
    // A frame whose position the odometry gate refused stays out of the ICP target when the
    // scenario says so (LocalizationSettings::gated_frames_in_target).
    if (!rec.localization.gated || scenario_.localization.gated_frames_in_target)
      localizer_->AddToMap(registration_points, T);
    target_ms = Ms(m1, Clock::now());
  }
  localizer_->EndFrame(T);
  last_points_world_.resize(body.size());
  for (size_t i = 0; i < body.size(); ++i) last_points_world_[i] = T * body[i];
  const auto t4 = Clock::now();
  if (!mapping_paused_ && !external && !map_->fused()) RecordReportRanges(body, T);
  Impl::ScoreInput in;
  in.true_pose = true_pose;
  in.estimate = T;
  in.camera = scenario_.camera;
  in.voxel = scenario_.map.threshold;
  in.score_landmarks =
      landmark_score_every_ > 0 && frame_counter_ % uint64_t(landmark_score_every_) == 0;
  const LocalizationMode mode = scenario_.localization.mode;
  const bool step_detects = mode == LocalizationMode::kLandmarks || mode == LocalizationMode::kBoth;
  ++frame_counter_;
  double scoring_ms = 0.0;
  if (impl_->queue) {
    // Beside the next step, on one thread (every part gives the same bytes for any count).
    in.camera.threads = 1;
    in.range = last_.range;
    in.detect = in.score_landmarks && !step_detects;
    if (in.score_landmarks && step_detects) in.landmarks = localizer_->landmarks();
    Impl* impl = impl_.get();
    const World* world = world_.get();
    const size_t index = frames_.size();
    impl->queue->Submit([impl, world, index, in = std::move(in)]() mutable {
      const auto s0 = Clock::now();
      impl->Score(*world, in);
      const double ms = Ms(s0, Clock::now());
      const std::lock_guard<std::mutex> lock(impl->timings_mutex);
      impl->scoring_ms.push_back({index, ms});
    });
  } else {
    // The detector runs on the robot's own image; in the landmark modes the step did it.
    if (in.score_landmarks && !step_detects) localizer_->DetectOnly(last_, T);
    if (in.score_landmarks) in.landmarks = localizer_->landmarks();
    in.range = scenario_.camera.noise.AnyOn() ? ImageF() : last_.range;
    impl_->Score(*world_, in);
    scoring_ms = Ms(t4, Clock::now());
  }
  rec.timings = {Ms(t0, t1), Ms(t1, t2), Ms(t2, t3), Ms(t3, t4),
                 Ms(t0, t4), target_ms,  scoring_ms, map_ms};
  rec.truth = true_pose;
  rec.estimate = robot_.EstimatedCameraPose();
  rec.online = rec.estimate;
  rec.odometry = rec.estimate;
  rec.odometry.position.x() = odometry_only_.x;
  rec.odometry.position.y() = odometry_only_.y;
  rec.odometry.yaw = odometry_only_.yaw;
  rec.map_points = map_->NumPoints();
  rec.odometry_delta = odometry_delta_;
  rec.bumped = bumped_since_frame_;
  odometry_delta_ = {};
  bumped_since_frame_ = false;
  if (external && !mapping_paused_) {
    open_frame_ = true;
    open_body_ = std::move(body);
  }
  estimate_trail_.push_back(robot_.Estimate());
  frames_.push_back(rec);
  return frames_.back();
}

void Simulation::InsertOpenFrame(const Eigen::Isometry3d& T) {
  map_->InsertFrame(open_body_, T, last_.intrinsics);
  if (!map_->fused()) RecordReportRanges(open_body_, T);
  for (size_t i = 0; i < open_body_.size(); ++i) last_points_world_[i] = T * open_body_[i];
  frames_.back().map_points = map_->NumPoints();
  open_frame_ = false;
  open_body_.clear();
}

void Simulation::FinishFrame() {
  if (open_frame_) InsertOpenFrame(robot_.EstimatedCameraPose().ToIsometry());
}

void Simulation::SetEstimate(const Pose& camera_pose) {
  if (scenario_.localization.mode != LocalizationMode::kExternal)
    throw InputError(std::string("set estimate: localization.mode is '") +
                     ToString(scenario_.localization.mode) +
                     "': the robot localizes itself; an outside estimate needs mode 'external'");
  const Pose& p = camera_pose;
  if (!(p.position.allFinite() && std::isfinite(p.yaw) && std::isfinite(p.pitch) &&
        std::isfinite(p.roll)))
    throw InputError("set estimate: the pose " + FormatPose(p) + " is not finite");
  const Eigen::Isometry3d T = p.ToIsometry();
  robot_.SetEstimateFromCamera(T);
  estimate_trail_.back() = robot_.Estimate();
  if (!open_frame_) return;
  frames_.back().estimate = frames_.back().online = p;
  InsertOpenFrame(T);
}

namespace {
Eigen::Vector3i VoxelIndex(const Eigen::Vector3d& p, double side) {
  const auto index = [side](double v) {
    return int(std::clamp(std::floor(v / side), double(-kCellIndexLimit), double(kCellIndexLimit)));
  };
  return {index(p.x()), index(p.y()), index(p.z())};
}
}  // namespace

void Simulation::RecordReportRanges(const std::vector<Eigen::Vector3d>& body,
                                    const Eigen::Isometry3d& T) {
  const double side = scenario_.map.threshold;
  for (const Eigen::Vector3d& b : body) {
    if (!b.allFinite()) continue;
    const float range = float(b.norm());  // the camera is the body frame's origin
    uint32_t bits;
    std::memcpy(&bits, &range, sizeof bits);
    bool inserted = false;
    uint32_t& v =
        impl_->report_range.FindOrInsert(PackCellKey(VoxelIndex(T * b, side)), bits, &inserted);
    float old;
    std::memcpy(&old, &v, sizeof old);
    if (!inserted && range < old) v = bits;
  }
}

void Simulation::Impl::Score(const World& world, ScoreInput& in) {
  const CameraIntrinsics& K = in.camera.intrinsics;
  // The noiseless view of the same pose (what the sensor could have seen).
  const ImageF exact =
      in.camera.noise.AnyOn() ? RenderRangeExact(world, in.true_pose, in.camera) : in.range;
  RecordSeenSurface(world, in.true_pose, exact, K, in.voxel, in.camera.threads);
  if (!in.score_landmarks) return;
  if (in.detect) {
    Measurement m;
    m.intrinsics = K;
    m.range = std::move(in.range);
    in.landmarks = Localizer::Detect(m, in.estimate, in.camera.threads);
  }
  ScoreLandmarks(in.true_pose, exact, K, in.landmarks);
  scored_landmarks = std::move(in.landmarks);
}

void Simulation::Impl::RecordSeenSurface(const World& w, const Pose& true_pose, const ImageF& exact,
                                         const CameraIntrinsics& K, double r, int threads) {
  const Eigen::Isometry3d T = true_pose.ToIsometry();
  const CameraIntrinsics& built = rays_for;
  if (rays.size() != size_t(exact.width) * size_t(exact.height) || built.width != K.width ||
      built.height != K.height || built.hfov != K.hfov) {
    rays.resize(size_t(exact.width) * size_t(exact.height));
    for (int row = 0; row < exact.height; ++row)
      for (int u = 0; u < exact.width; ++u)
        rays[size_t(row) * size_t(exact.width) + size_t(u)] = K.UnitRay(u, row);
    rays_for = K;
  }
  if (!seen || seen->voxel() != r) {
    // Every hit lies in the world's bounds (outside the grid, below the floor and above the
    // ceiling is filled); voxels outside them would still be kept, only slower.
    Eigen::Vector3d lo(w.origin.x(), w.origin.y(), std::min(w.floor_min, w.floor));
    Eigen::Vector3d hi(w.origin.x() + w.Extent().x(), w.origin.y() + w.Extent().y(), w.ceiling);
    for (const VoxelObject& o : w.objects) lo = lo.cwiseMin(o.position), hi = hi.cwiseMax(o.Max());
    seen = std::make_unique<eval::SeenSurface>(r, lo, hi);
  }
  seen->AddImage(exact, rays, T, threads);
}

void Simulation::Impl::ScoreLandmarks(const Pose& true_pose, const ImageF& exact,
                                      const CameraIntrinsics& K,
                                      const std::vector<Landmark>& found) {
  // The detector is scored, not the pose: detections go to the world with the TRUE pose.
  const Eigen::Isometry3d T = true_pose.ToIsometry();
  std::vector<Eigen::Vector3d> detected;
  for (const Landmark& l : found) detected.push_back(T * l.point);
  const auto visible = eval::VisibleCorners(corners, true_pose, K, exact);
  const eval::LandmarkScore s = eval::MatchLandmarks(detected, visible, 0.1);
  LandmarkTotals& t = landmarks;
  ++t.frames;
  t.detections += detected.size();
  t.true_positives += s.true_positives;
  t.false_positives += s.false_positives;
  t.visible += s.visible;
  t.matched += s.matched_corners;
}

void Simulation::OverlapScoring(bool on, int nice) {
  FinishScoring();
  impl_->queue.reset();
  impl_->scoring_nice = nice;
  if (on) impl_->queue = std::make_unique<ScoringQueue>(kScoringDepth, nice);
}

bool Simulation::overlapped_scoring() const { return impl_->queue != nullptr; }

void Simulation::WaitScoring() const {
  if (impl_->queue) impl_->queue->Wait();
}

void Simulation::FinishScoring() {
  WaitScoring();
  std::vector<std::pair<size_t, double>> done;
  {
    const std::lock_guard<std::mutex> lock(impl_->timings_mutex);
    done.swap(impl_->scoring_ms);
  }
  for (const auto& [index, ms] : done)
    if (index < frames_.size()) frames_[index].timings.scoring = ms;
}

const std::vector<Landmark>& Simulation::last_landmarks() const {
  const LocalizationMode mode = scenario_.localization.mode;
  if (!impl_->queue || mode == LocalizationMode::kLandmarks || mode == LocalizationMode::kBoth)
    return localizer_->landmarks();
  WaitScoring();
  return impl_->scored_landmarks;
}
const LandmarkTotals& Simulation::landmark_totals() const {
  WaitScoring();
  return impl_->landmarks;
}

const FrameRecord& Simulation::Step(const Motion& m) {
  switch (m.kind) {
    case Motion::Kind::kDrive:
      Drive(m.value);
      break;
    case Motion::Kind::kTurn:
      Turn(m.value);
      break;
    case Motion::Kind::kHeight:
      SetSensorHeight(m.value);
      break;
    case Motion::Kind::kPitch:
      SetSensorPitch(m.value);
      break;
    case Motion::Kind::kKidnap:
      Kidnap(m.target);
      break;
    case Motion::Kind::kLost:
      lost_ = true;
      break;
    case Motion::Kind::kMeasure:
      break;
  }
  return Measure();
}

bool Simulation::StepScript() {
  if (ScriptDone()) return false;
  Step(script_[script_pos_++]);
  return true;
}

LocalizationReport Simulation::Localize(const std::vector<Eigen::Vector3d>& body) {
  Eigen::Isometry3d T = robot_.EstimatedCameraPose().ToIsometry();
  const LocalizationMode mode = scenario_.localization.mode;
  LocalizationReport rep;
  if (mode == LocalizationMode::kLandmarks || mode == LocalizationMode::kBoth) {
    rep = localizer_->CorrectWithLandmarks(last_, &T);  // in "both", ICP starts from it
    if (rep.accepted) robot_.SetEstimateFromCamera(T);
  }
  if (mode == LocalizationMode::kIcp || mode == LocalizationMode::kBoth) {
    const LocalizationReport icp = localizer_->Correct(body, &T);
    if (icp.attempted) {
      if (!rep.message.empty() && !icp.message.empty()) rep.message += "; ";
      rep.message += icp.message;
      rep.attempted = true;
      rep.accepted = icp.accepted || rep.accepted;
      rep.fitness = icp.fitness;
      rep.rmse = icp.rmse;
      rep.iterations = icp.iterations;
      rep.information_min = icp.information_min;
      rep.degenerate = icp.degenerate;
      rep.position_sigma = icp.position_sigma;
      rep.yaw_sigma = icp.yaw_sigma;
      rep.yaw_drift = icp.yaw_drift;
      rep.correction_m = icp.correction_m;
      rep.correction_yaw = icp.correction_yaw;
      rep.correction_sigmas = icp.correction_sigmas;
      rep.gated = icp.gated;
    }
    if (icp.accepted) robot_.SetEstimateFromCamera(T);
  }
  return rep;
}

void Simulation::ResetLocalizer() {
  FinishScoring();
  impl_->scored_landmarks.clear();
  localizer_ = std::make_unique<Localizer>(scenario_.localization);
  if (scenario_.localization.icp_target_fused) localizer_->SetFusedMap(&map_->surfels());
  graph_records_.clear();
}

void Simulation::PauseMapping(bool paused) {
  if (mapping_paused_ && !paused) localizer_->BreakChain();
  mapping_paused_ = paused;
}

size_t Simulation::keyframes() const {
  return localizer_->pose_graph() ? localizer_->pose_graph()->keyframes() : 0;
}
int Simulation::loop_closures() const {
  return localizer_->pose_graph() ? localizer_->pose_graph()->loop_closures() : 0;
}

void Simulation::ResetMap() {
  FinishScoring();
  map_ = std::make_unique<PointMap>(ResolvedMapOptions(scenario_));
  open_frame_ = false;
  open_body_.clear();
  mapping_paused_ = false;
  impl_->seen.reset();
  impl_->report_range.Clear();
  ResetLocalizer();
}

void Simulation::ResetRobot() {
  FinishFrame();
  truth_ = odometry_only_ = scenario_.start;
  robot_ = Robot(scenario_.start, robot_.SensorHeight(), robot_.SensorPitch());
  true_trail_ = {truth_};
  estimate_trail_ = {robot_.Estimate()};
  script_pos_ = 0;
  localizer_->BreakChain();  // the estimate jumped back to the start
}

void Simulation::LoadWorld(const std::string& path_or_default) {
  World w = LoadWorldOrDefault(path_or_default);  // throws before anything changes
  FinishScoring();                                // the scoring jobs read the world
  const Scenario old = scenario_;
  Scenario s = scenario_;
  s.world = path_or_default;
  if (path_or_default != "default") s.tour = false;
  std::swap(*world_, w);
  try {
    scenario_ = s;
    if (!DiscFree(scenario_.start.x, scenario_.start.y)) {
      // The start is not free in the new world: take the first free cell from the south-west.
      bool found = false;
      for (int iy = 0; iy < world_->rows && !found; ++iy)
        for (int ix = 0; ix < world_->cols && !found; ++ix) {
          const Eigen::Vector2d c =
              world_->CellMin(ix, iy) + Eigen::Vector2d::Constant(world_->scale / 2);
          if (DiscFree(c.x(), c.y())) {
            scenario_.start = {c.x(), c.y(), 0.0};
            found = true;
          }
        }
      if (!found)
        throw InputError(path_or_default + ": no free place for a robot of radius " +
                         std::to_string(scenario_.robot_radius) + " m");
    }
    Init();
  } catch (...) {
    // Init() checks before it resets anything, so restoring world and scenario is enough.
    std::swap(*world_, w);
    scenario_ = old;
    throw;
  }
}

void Simulation::SetCamera(const CameraOptions& c) {
  c.Validate("camera");
  scenario_.camera = c;
}

void Simulation::SetMapSettings(const MapSettings& m) {
  Scenario s = scenario_;
  s.map = m;
  s.Validate();
  scenario_ = s;
  ResetMap();
}

void Simulation::SetOdometryNoise(const OdometryNoise& n) {
  n.Validate("odometry");
  scenario_.odometry = n;
}

void Simulation::SetLocalization(const LocalizationSettings& l) {
  scenario_.localization = l;
  ResetLocalizer();
}

Simulation::MapScore Simulation::ScoreMap() const {
  WaitScoring();
  MapScore s;
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> ranges;
  if (map_->fused()) {
    // PointMap::Points' positions and ranges (its fused path copies exactly these from the
    // same surfels, in the same order), without its copy of every other field.
    const std::vector<SurfelValue> surfels = map_->surfels().Surfels();
    pts.reserve(surfels.size());
    ranges.reserve(surfels.size());
    for (const SurfelValue& v : surfels) {
      pts.push_back(v.position);
      ranges.push_back(v.range);
    }
  } else {
    for (const MapPoint& p : map_->Points()) {
      pts.push_back(p.position);
      ranges.push_back(p.range);
    }
  }
  const std::vector<double> d = eval::SurfaceDistances(*world_, pts, 0.5);
  const eval::MapAccuracyResult a = eval::SummarizeDistances(d);
  s.accuracy_mean = a.mean;
  s.accuracy_max = a.max;
  s.accuracy_p95 = a.p95;
  s.accuracy_p99 = a.p99;
  std::vector<double> banded_d;
  if (!map_->fused()) {
    // The report's map keeps no ranges: the nearest range recorded in each point's voxel.
    const double side = scenario_.map.threshold;
    std::vector<double> banded_r;
    const auto nearest_range = [&](const Eigen::Vector3i& c) {
      const uint32_t v = impl_->report_range.Find(PackCellKey(c));
      float r = std::numeric_limits<float>::infinity();
      if (v != CellHashTable::kNone) std::memcpy(&r, &v, sizeof r);
      return r;
    };
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3i c = VoxelIndex(pts[i], side);
      float best = nearest_range(c);  // its own voxel, else the nearest of its neighbours'
      if (!std::isfinite(best))
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              best = std::min(best, nearest_range(c + Eigen::Vector3i(dx, dy, dz)));
      if (!std::isfinite(best)) {
        ++s.unbanded;
        continue;
      }
      banded_d.push_back(d[i]);
      banded_r.push_back(best);
    }
    ranges = std::move(banded_r);
  }
  for (const eval::RangeBandAccuracy& b :
       eval::AccuracyByRange(map_->fused() ? d : banded_d, ranges, {0, 2, 4, 6, 8}))
    s.bands.push_back({b.lo, b.hi, b.accuracy.mean, b.accuracy.p95, b.accuracy.count});
  static const std::vector<Eigen::Vector3d> kNothingSeen;
  s.completeness = eval::Completeness(impl_->seen ? impl_->seen->points() : kNothingSeen, pts,
                                      2.0 * scenario_.map.threshold, scenario_.camera.threads);
  return s;
}

namespace {
std::vector<StampedPose> ToTum(const std::vector<FrameRecord>& frames, Pose FrameRecord::*which) {
  std::vector<StampedPose> out;
  for (const FrameRecord& f : frames)
    out.push_back({f.timestamp, BodyToOpticalPose((f.*which).ToIsometry())});
  return out;
}
}  // namespace

std::vector<StampedPose> Simulation::TrueTrajectory() const {
  return ToTum(frames_, &FrameRecord::truth);
}
std::vector<StampedPose> Simulation::OdometryTrajectory() const {
  return ToTum(frames_, &FrameRecord::odometry);
}
std::vector<StampedPose> Simulation::EstimatedTrajectory() const {
  return ToTum(frames_, &FrameRecord::estimate);
}
std::vector<StampedPose> Simulation::OnlineTrajectory() const {
  return ToTum(frames_, &FrameRecord::online);
}

}  // namespace ceilsim
