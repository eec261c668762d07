#include "ceilsim/sim/relocalization_loop.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"
#include "ceilsim/mapping/point_map.h"

namespace ceilsim {

void RelocalizationLoopOptions::Validate() const {
  if (!(recovery_turn > 0.0 && recovery_turn <= 2 * kPi))
    throw InputError("relocalization_loop.recovery_turn = " +
                     std::to_string(Rad2Deg(recovery_turn)) + " deg: must be in (0, 360]");
  if (max_frames < 1)
    throw InputError("relocalization_loop.max_frames = " + std::to_string(max_frames) +
                     ": must be >= 1");
  if (max_searches < 1)
    throw InputError("relocalization_loop.max_searches = " + std::to_string(max_searches) +
                     ": must be >= 1");
  if (!(suspect_fitness >= 0.0 && suspect_fitness <= 1.0))
    throw InputError("relocalization_loop.suspect_fitness = " + std::to_string(suspect_fitness) +
                     ": must be in [0, 1]");
  if (!(max_contradicted > 0.0 && max_contradicted <= 1.0))
    throw InputError("relocalization_loop.max_contradicted = " + std::to_string(max_contradicted) +
                     ": must be in (0, 1]");
  if (snapshot_every < 1)
    throw InputError("relocalization_loop.snapshot_every = " + std::to_string(snapshot_every) +
                     ": must be >= 1");
  if (check_beams < 3)
    throw InputError("relocalization_loop.check_beams = " + std::to_string(check_beams) +
                     ": must be >= 3");
  if (!(support_distance > 0.0 && std::isfinite(support_distance)))
    throw InputError("relocalization_loop.support_distance = " + std::to_string(support_distance) +
                     ": must be > 0");
  if (!(min_supported >= 0.0 && min_supported <= 1.0))
    throw InputError("relocalization_loop.min_supported = " + std::to_string(min_supported) +
                     ": must be in [0, 1]");
  if (!(max_dead_reckoning_m >= 0.0 && std::isfinite(max_dead_reckoning_m)))
    throw InputError("relocalization_loop.max_dead_reckoning_m = " +
                     std::to_string(max_dead_reckoning_m) + ": must be >= 0");
  if (!(max_dead_reckoning_yaw >= 0.0 && max_dead_reckoning_yaw <= kPi))
    throw InputError("relocalization_loop.max_dead_reckoning_yaw = " +
                     std::to_string(Rad2Deg(max_dead_reckoning_yaw)) + " deg: must be in [0, 180]");
  if (min_check_beams < 1)
    throw InputError("relocalization_loop.min_check_beams = " + std::to_string(min_check_beams) +
                     ": must be >= 1");
  detector.Validate();
  relocalizer.Validate();
}

const char* ToString(LoopState s) {
  switch (s) {
    case LoopState::kTracking:
      return "tracking";
    case LoopState::kLost:
      return "lost";
    case LoopState::kGaveUp:
      return "gave up";
  }
  return "?";
}

RelocalizationLoop::RelocalizationLoop(const RelocalizationLoopOptions& options)
    : options_(options), detector_(options.detector) {
  options_.Validate();
}

RelocalizationLoop::~RelocalizationLoop() = default;

void RelocalizationLoop::Reset() {
  reloc_.reset();
  detector_.Reset();
  verdict_ = {};
  check_ = {};
  supported_share_ = 0.0;
  AnchorDeadReckoning();
  snapshot_ = current_ = {};
  snapshot_map_.Clear();
  snapshot_stale_ = false;
  snapshot_frame_ = -1;
  last_step_ = {};
  state_ = LoopState::kTracking;
  frames_seen_ = 0;
  search_frames_ = searches_ = 0;
}

const std::vector<relocalization::Particle>& RelocalizationLoop::hypotheses() const {
  static const std::vector<relocalization::Particle> kNone;
  return reloc_ ? reloc_->hypotheses() : kNone;
}

const std::vector<PlanarPose>& RelocalizationLoop::tracked() const {
  static const std::vector<PlanarPose> kNone;
  return reloc_ ? reloc_->tracked() : kNone;
}

LoopState RelocalizationLoop::Observe(Simulation& sim) {
  if (state_ != LoopState::kTracking || sim.frames().size() == frames_seen_) return state_;
  frames_seen_ = sim.frames().size();
  if (sim.lost()) {
    StartSearch(sim, "told lost");
    return state_;
  }
  const LocalizationReport& l = sim.frames().back().localization;
  // A frame the localizer could not register at all (too few points within its range: a view
  // down a corridor or across a hall longer than max_range) says nothing about being lost. Its
  // report has attempted set and fitness 0; counted as a collapsed registration, three such
  // frames in a row made an explorer "lost" 2.6 cm from the truth (docs/navigation.md).
  bool registered = l.attempted && l.message.rfind("too few points", 0) != 0;
  const bool suspect =
      registered &&
      (relocalization::JudgeRegistration(l.fitness, l.rmse, options_.detector).bad_frame ||
       l.fitness < options_.suspect_fitness);
  if (suspect) {
    check_ = CheckAgainstMap(sim, &supported_share_);
    ++checks_;
    if (check_.beams >= size_t(options_.min_check_beams) &&
        check_.contradicted_share() >= options_.max_contradicted) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "scan contradicts the map: %.0f %% of %zu beams cross its walls (fitness %.2f)",
                    100.0 * check_.contradicted_share(), check_.beams, l.fitness);
      verdict_ = detector_.Update(true, l.fitness, l.rmse);
      StartSearch(sim, why);
      return state_;
    }
    // Nothing to register against (unmapped space, only floor in view): dead reckoning, not
    // a collapse (the open hall of 2026-12-22: "lost" although odometry alone was right).
    // So is a registration whose information is degenerate in every direction it solves for
    // (the localizer left them all to odometry: a far pillar, a patch of floor).
    const int directions = sim.scenario().localization.planar ? 3 : 6;
    if (check_.beams < size_t(options_.min_check_beams) ||
        supported_share_ < options_.min_supported || l.degenerate >= directions) {
      registered = false;
      ++unsupported_;
    }
  }
  verdict_ = detector_.Update(registered, l.fitness, l.rmse);
  if (verdict_.lost) {
    StartSearch(sim, "registration collapsed: " + verdict_.reason);
    return state_;
  }
  const LocalizationMode mode = sim.scenario().localization.mode;
  const bool icp = mode == LocalizationMode::kIcp || mode == LocalizationMode::kBoth;
  if (!icp || (registered && l.accepted && !verdict_.bad_frame)) {
    AnchorDeadReckoning();  // (without registration only told lost starts a search)
  } else {  // dead reckoning over this frame's motion (the robot's own odometry belief)
    const LocalizationSettings& b = sim.scenario().localization;
    const PlanarPose& d = sim.frames().back().odometry_delta;
    const double driven = std::hypot(d.x, d.y);
    dr_position_ += b.motion_distance_sigma * driven + driven * DeadReckoningYaw();
    dr_distance_ += driven;
    dr_turn_var_ += std::pow(b.motion_turn_sigma * std::abs(d.yaw), 2);
    dr_drift_ += b.motion_yaw_per_m * driven;
    const bool far =
        options_.max_dead_reckoning_m > 0.0 && dr_position_ > options_.max_dead_reckoning_m;
    const bool turned = options_.max_dead_reckoning_yaw > 0.0 &&
                        DeadReckoningYaw() > options_.max_dead_reckoning_yaw;
    if (far || turned) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "dead reckoning too uncertain: %.2f m, %.1f deg (1 sigma) over %.1f m since "
                    "the last registration",
                    dr_position_, Rad2Deg(DeadReckoningYaw()), dr_distance_);
      StartSearch(sim, why);
      return state_;
    }
  }
  const int index = sim.frames().back().index;
  if (!suspect && verdict_.streak == 0 &&
      (snapshot_frame_ < 0 || index - snapshot_frame_ >= options_.snapshot_every)) {
    snapshot_map_ = sim.map();
    snapshot_stale_ = true;
    snapshot_frame_ = index;
  }
  return state_;
}

double RelocalizationLoop::DeadReckoningYaw() const { return dr_drift_ + std::sqrt(dr_turn_var_); }

const PointCloud& RelocalizationLoop::Snapshot() const {
  if (snapshot_stale_) {
    snapshot_ = snapshot_map_.ToCloud();
    snapshot_stale_ = false;
  }
  return snapshot_;
}

const PointCloud& RelocalizationLoop::MapForSearch(const Simulation& sim) {
  if (snapshot_frame_ >= 0) return Snapshot();
  current_ = sim.map().ToCloud();  // nothing judged good yet: the map as it is
  return current_;
}

relocalization::ScanAgreement RelocalizationLoop::CheckAgainstMap(const Simulation& sim,
                                                                  double* supported) const {
  *supported = 0.0;
  const relocalization::RelocalizerOptions& ro = options_.relocalizer;
  const PointCloud fresh = snapshot_frame_ < 0 ? sim.map().ToCloud() : PointCloud{};
  const PointCloud& map = snapshot_frame_ < 0 ? fresh : Snapshot();
  const double h = sim.robot().SensorHeight();
  std::vector<Eigen::Vector2d> band;
  std::vector<uint32_t> counts;
  for (size_t i = 0; i < map.points.size(); ++i) {
    const Eigen::Vector3d& p = map.points[i];
    if (p.z() < h - ro.beams.band.below || p.z() > h + ro.beams.band.above) continue;
    band.emplace_back(p.x(), p.y());
    if (!map.counts.empty()) counts.push_back(map.counts[i]);
  }
  if (band.empty()) return {};
  const relocalization::LikelihoodField field(band, ro.field);
  const relocalization::SolidCells solid(field, band, counts, ro.solid);
  relocalization::ScanBeamOptions bo = ro.beams;
  bo.max_beams = options_.check_beams;
  const std::vector<Eigen::Vector2d> beams =
      relocalization::ScanBeams(sim.last_measurement(), sim.robot().SensorPitch(), bo);
  const PlanarPose e = sim.robot().Estimate();
  const double c = std::cos(e.yaw), s = std::sin(e.yaw);
  size_t near = 0;
  for (const Eigen::Vector2d& b : beams)
    near += field.Distance(e.x + c * b.x() - s * b.y(), e.y + s * b.x() + c * b.y()) <=
            options_.support_distance;
  if (!beams.empty()) *supported = double(near) / double(beams.size());
  return relocalization::CheckScan(field, solid, beams, e, ro.agreement);
}

void RelocalizationLoop::StartSearch(Simulation& sim, const std::string& cause) {
  RelocalizationEvent e;
  e.frame = sim.frames().back().index;
  e.cause = cause;
  events_.push_back(e);
  state_ = LoopState::kLost;
  sim.PauseMapping(true);  // the search's frames stay out of the map until the pose is found
  searches_ = 1;
  search_frames_ = 0;
  const auto t0 = std::chrono::steady_clock::now();
  relocalization::RelocalizerOptions ro = options_.relocalizer;
  ro.robot_radius = sim.scenario().robot_radius;
  try {
    reloc_ = std::make_unique<relocalization::Relocalizer>(
        MapForSearch(sim), sim.robot().SensorHeight(), sim.robot().SensorPitch(), ro);
  } catch (const InputError& err) {  // e.g. a map without points in the scan band
    reloc_.reset();
    state_ = LoopState::kGaveUp;
    sim.PauseMapping(false);  // given up: the robot maps again (it stays lost)
    events_.back().cause += std::string("; cannot relocalize: ") + err.what();
    return;
  }
  events_.back().compute_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  reloc_->Reset(ro.seed * 1000003u + uint64_t(e.frame));
  search_prior_ = options_.use_prior && !sim.lost();
  if (search_prior_) reloc_->SetPrior(sim.robot().Estimate());
  UpdateSearch(sim);
}

void RelocalizationLoop::UpdateSearch(Simulation& sim) {
  const FrameRecord& f = sim.frames().back();
  OdometryReading odo;  // "drive then turn" from the previous frame's dead reckoning
  if (search_frames_ > 0) {
    const double dx = f.odometry.position.x() - last_odometry_.position.x();
    const double dy = f.odometry.position.y() - last_odometry_.position.y();
    odo.distance = std::cos(last_odometry_.yaw) * dx + std::sin(last_odometry_.yaw) * dy;
    odo.turn = WrapAngle(f.odometry.yaw - last_odometry_.yaw);
  }
  last_odometry_ = f.odometry;
  last_step_ = reloc_->Update(sim.last_measurement(), odo);
  RelocalizationEvent& e = events_.back();
  e.compute_ms += last_step_.compute_ms;
  ++e.frames;
  ++search_frames_;
  if (reloc_->found()) {
    const PlanarPose p = reloc_->best(), now = sim.robot().Estimate();
    sim.InjectOdometryError(p.x - now.x, p.y - now.y, WrapAngle(p.yaw - now.yaw));
    sim.ClearLost();
    sim.PauseMapping(false);
    detector_.Reset();
    AnchorDeadReckoning();
    verdict_ = {};
    e.found = true;
    e.pose = p;
    state_ = LoopState::kTracking;
  } else if (search_frames_ >= options_.max_frames) {
    if (++searches_ > options_.max_searches) {
      state_ = LoopState::kGaveUp;
      sim.PauseMapping(false);  // given up: the robot maps again (it stays lost)
    } else {                    // start over: new particles, the current frame first
      reloc_->Reset(options_.relocalizer.seed * 1000003u + uint64_t(f.index));
      if (search_prior_) reloc_->SetPrior(sim.robot().Estimate());
      search_frames_ = 0;
      UpdateSearch(sim);
    }
  }
}

LoopState RelocalizationLoop::Recover(Simulation& sim) {
  if (state_ != LoopState::kLost) return state_;
  sim.Turn(options_.recovery_turn);
  sim.Measure();
  frames_seen_ = sim.frames().size();
  UpdateSearch(sim);
  return state_;
}

int RelocalizationLoop::AfterStep(Simulation& sim) {
  int n = 0;
  Observe(sim);
  while (state_ == LoopState::kLost) {
    Recover(sim);
    ++n;
  }
  return n;
}

}  // namespace ceilsim
