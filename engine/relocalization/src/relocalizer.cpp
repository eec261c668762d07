#include "ceilsim/relocalization/relocalizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/voxel_downsample.h"
#include "ceilsim/relocalization/low_variance_resampling.h"

namespace ceilsim::relocalization {
namespace {

using Clock = std::chrono::steady_clock;

void Require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok)
    throw InputError("relocalization." + field + " = " + std::to_string(value) + ": must be " +
                     rule);
}

uint64_t CellKey(int64_t ix, int64_t iy) {
  return (uint64_t(ix + (int64_t(1) << 31)) << 32) | uint64_t(uint32_t(iy + (int64_t(1) << 31)));
}

}  // namespace

const char* ToString(RelocalizationStatus s) {
  switch (s) {
    case RelocalizationStatus::kSearching:
      return "searching";
    case RelocalizationStatus::kFound:
      return "found";
    case RelocalizationStatus::kNoData:
      return "no data";
  }
  return "?";
}

void RelocalizerOptions::Validate() const {
  field.Validate();
  auto finite = [](double v) { return std::isfinite(v); };
  Require(beams.band.below >= 0 && finite(beams.band.below), "beams.band.below", beams.band.below,
          ">= 0");
  Require(beams.band.above >= 0 && finite(beams.band.above), "beams.band.above", beams.band.above,
          ">= 0");
  Require(beams.band.below + beams.band.above > 0, "beams.band.above", beams.band.above,
          "> 0 when band.below is 0 (the band is empty)");
  Require(beams.voxel > 0 && finite(beams.voxel), "beams.voxel", beams.voxel, "> 0");
  Require(beams.max_beams >= 3, "beams.max_beams", beams.max_beams, ">= 3");
  Require(beams.pixel_step >= 1, "beams.pixel_step", beams.pixel_step, ">= 1");
  Require(robot_radius >= 0 && finite(robot_radius), "robot_radius", robot_radius, ">= 0");
  Require(free_cell > 0 && finite(free_cell), "free_cell", free_cell, "> 0");
  Require(finite(floor_max_z), "floor_max_z", floor_max_z, "finite");
  Require(initial_particles >= 1, "initial_particles", initial_particles, ">= 1");
  Require(particles >= 1, "particles", particles, ">= 1");
  Require(effective_beams > 0 && finite(effective_beams), "effective_beams", effective_beams,
          "> 0");
  Require(motion_distance_sigma >= 0 && finite(motion_distance_sigma), "motion_distance_sigma",
          motion_distance_sigma, ">= 0");
  Require(motion_turn_sigma >= 0 && finite(motion_turn_sigma), "motion_turn_sigma",
          motion_turn_sigma, ">= 0");
  Require(jitter_xy >= 0 && finite(jitter_xy), "jitter_xy", jitter_xy, ">= 0");
  Require(jitter_yaw >= 0 && finite(jitter_yaw), "jitter_yaw", jitter_yaw, ">= 0");
  Require(alpha_slow > 0 && alpha_slow < 1, "alpha_slow", alpha_slow, "in (0, 1)");
  Require(alpha_fast > alpha_slow && alpha_fast <= 1, "alpha_fast", alpha_fast,
          "in (alpha_slow, 1]");
  Require(max_injection >= 0 && max_injection <= 1, "max_injection", max_injection, "in [0, 1]");
  Require(cluster_radius > 0 && finite(cluster_radius), "cluster_radius", cluster_radius, "> 0");
  Require(cluster_yaw > 0 && cluster_yaw <= kPi, "cluster_yaw", cluster_yaw, "in (0, pi]");
  Require(converge_mass > 0 && converge_mass <= 1, "converge_mass", converge_mass, "in (0, 1]");
  Require(min_frames >= 1, "min_frames", min_frames, ">= 1");
  Require(icp_voxel > 0 && finite(icp_voxel), "icp_voxel", icp_voxel, "> 0");
  Require(icp_max_correspondence > 0 && finite(icp_max_correspondence), "icp_max_correspondence",
          icp_max_correspondence, "> 0");
  Require(verify_min_fitness >= 0 && verify_min_fitness <= 1, "verify_min_fitness",
          verify_min_fitness, "in [0, 1]");
  Require(verify_max_rmse > 0 && finite(verify_max_rmse), "verify_max_rmse", verify_max_rmse,
          "> 0");
  Require(verify_max_shift > 0 && finite(verify_max_shift), "verify_max_shift", verify_max_shift,
          "> 0");
  Require(verify_max_turn > 0 && finite(verify_max_turn), "verify_max_turn", verify_max_turn,
          "> 0");
  agreement.Validate();
  solid.Validate();
  Require(verify_min_explained >= 0 && verify_min_explained <= 1, "verify_min_explained",
          verify_min_explained, "in [0, 1]");
  Require(verify_frame_yaw >= 0 && verify_frame_yaw <= kPi, "verify_frame_yaw", verify_frame_yaw,
          "in [0, pi]");
  Require(hypotheses_checked >= 1, "hypotheses_checked", hypotheses_checked, ">= 1");
  Require(verify_max_contradicted >= 0 && verify_max_contradicted <= 1, "verify_max_contradicted",
          verify_max_contradicted, "in [0, 1]");
  Require(threads >= 1, "threads", threads, ">= 1");
}

Relocalizer::Relocalizer(const std::vector<Eigen::Vector3d>& map_points, double sensor_height,
                         double sensor_pitch, const RelocalizerOptions& options)
    : Relocalizer(PointCloud{map_points, {}, {}}, sensor_height, sensor_pitch, options) {}

Relocalizer::Relocalizer(const PointCloud& map, double sensor_height, double sensor_pitch,
                         const RelocalizerOptions& options)
    : options_(options), sensor_height_(sensor_height), sensor_pitch_(sensor_pitch) {
  const auto t0 = Clock::now();
  options_.Validate();
  Require(std::isfinite(sensor_height), "sensor_height", sensor_height, "finite");
  Require(std::abs(sensor_pitch) <= kPi / 2, "sensor_pitch", sensor_pitch, "in [-pi/2, pi/2]");
  const std::vector<Eigen::Vector3d>& map_points = map.points;
  const bool counted = !map.counts.empty();
  if (counted && map.counts.size() != map_points.size())
    throw InputError("relocalization: " + std::to_string(map.counts.size()) +
                     " observation counts for " + std::to_string(map_points.size()) +
                     " map points");
  std::vector<Eigen::Vector2d> band;
  std::vector<uint32_t> band_counts;
  const HeightBand& hb = options_.beams.band;
  for (size_t i = 0; i < map_points.size(); ++i) {
    const Eigen::Vector3d& p = map_points[i];
    if (p.z() < sensor_height - hb.below || p.z() > sensor_height + hb.above) continue;
    band.emplace_back(p.x(), p.y());
    if (counted) band_counts.push_back(map.counts[i]);
  }
  field_ = LikelihoodField(band, options_.field);
  solid_ = SolidCells(field_, band, band_counts, options_.solid);

  // Free space: floor-evidence cells (dilated by one) whose centre keeps the robot's radius
  // from the band's obstacles; without floor points, every such cell of the field.
  const double s = options_.free_cell;
  std::unordered_set<uint64_t> floor;
  for (const Eigen::Vector3d& p : map_points)
    if (p.z() < options_.floor_max_z && p.z() < sensor_height - options_.beams.band.below)
      floor.insert(CellKey(int64_t(std::floor(p.x() / s)), int64_t(std::floor(p.y() / s))));
  const Eigen::Vector2d lo = field_.origin();
  const Eigen::Vector2d hi =
      lo + field_.resolution() * Eigen::Vector2d(field_.cols(), field_.rows());
  const int64_t x0 = int64_t(std::floor(lo.x() / s)), x1 = int64_t(std::ceil(hi.x() / s));
  const int64_t y0 = int64_t(std::floor(lo.y() / s)), y1 = int64_t(std::ceil(hi.y() / s));
  for (int64_t iy = y0; iy < y1; ++iy)
    for (int64_t ix = x0; ix < x1; ++ix) {
      const Eigen::Vector2d centre((double(ix) + 0.5) * s, (double(iy) + 0.5) * s);
      if (!(field_.Distance(centre.x(), centre.y()) >= options_.robot_radius)) continue;
      bool floor_near = floor.empty();
      for (int dy = -1; dy <= 1 && !floor_near; ++dy)
        for (int dx = -1; dx <= 1 && !floor_near; ++dx)
          floor_near = floor.count(CellKey(ix + dx, iy + dy)) > 0;
      if (floor_near) free_cells_.emplace_back(double(ix) * s, double(iy) * s);
    }
  if (free_cells_.empty())
    throw InputError("relocalization: the map has no free cell at least robot_radius = " +
                     std::to_string(options_.robot_radius) + " m from its obstacles");

  localization::TargetIndexOptions to;
  to.threads = options_.threads;
  target_ = std::make_unique<localization::TargetIndex>(
      localization::VoxelDownsample(map_points, options_.icp_voxel), std::vector<Eigen::Vector3d>{},
      to);
  Reset(options_.seed);
  build_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Relocalizer::~Relocalizer() = default;
Relocalizer::Relocalizer(Relocalizer&&) noexcept = default;
Relocalizer& Relocalizer::operator=(Relocalizer&&) noexcept = default;

double Relocalizer::free_area() const {
  return double(free_cells_.size()) * options_.free_cell * options_.free_cell;
}

void Relocalizer::SetSensorMount(double height, double pitch) {
  sensor_height_ = height;
  sensor_pitch_ = pitch;
}

Particle Relocalizer::RandomFreeParticle() {
  const size_t k =
      std::min(free_cells_.size() - 1, size_t(rng_.Uniform() * double(free_cells_.size())));
  Particle p;
  p.x = free_cells_[k].x() + rng_.Uniform() * options_.free_cell;
  p.y = free_cells_[k].y() + rng_.Uniform() * options_.free_cell;
  p.yaw = WrapAngle((2.0 * rng_.Uniform() - 1.0) * kPi);
  return p;
}

void Relocalizer::SpreadUniform(size_t count, std::vector<Particle>* out) {
  out->resize(count);
  for (Particle& p : *out) {
    p = RandomFreeParticle();
    p.weight = 1.0 / double(count);
  }
}

void Relocalizer::Reset(uint64_t seed) {
  rng_ = Rng(seed, 0x4E10C);
  frames_ = 0;
  found_ = false;
  w_slow_ = w_fast_ = 0.0;
  best_ = {};
  history_.clear();
  odometry_ = {};
  SpreadUniform(size_t(options_.initial_particles), &particles_);
}

void Relocalizer::ApplyMotion(const OdometryReading& odo) {
  // Drive along the heading, then turn, each with Gaussian noise proportional to its size
  // (Probabilistic Robotics Table 5.6, with the robot's own "drive then turn" motion).
  const double sd = options_.motion_distance_sigma * std::abs(odo.distance);
  const double st = options_.motion_turn_sigma * std::abs(odo.turn);
  for (Particle& p : particles_) {
    const double d = odo.distance + sd * rng_.Normal();
    p.x += d * std::cos(p.yaw);
    p.y += d * std::sin(p.yaw);
    p.yaw = WrapAngle(p.yaw + odo.turn + st * rng_.Normal());
  }
}

std::vector<double> Relocalizer::ScanLogLikelihoods(
    const std::vector<Eigen::Vector2d>& beams) const {
  std::vector<double> L(particles_.size());
  const float* table = field_.log_table();
  const double lo = field_.log_outside();
  const double ox = field_.origin().x(), oy = field_.origin().y(), inv = 1.0 / field_.resolution();
  const int cols = field_.cols(), rows = field_.rows();
  auto work = [&](size_t first, size_t last) {
    for (size_t i = first; i < last; ++i) {
      const Particle& p = particles_[i];
      const double c = std::cos(p.yaw), s = std::sin(p.yaw);
      const double px = (p.x - ox) * inv, py = (p.y - oy) * inv;
      double sum = 0.0;
      for (const Eigen::Vector2d& b : beams) {
        const double fx = px + (c * b.x() - s * b.y()) * inv;
        const double fy = py + (s * b.x() + c * b.y()) * inv;
        if (fx >= 0 && fy >= 0 && fx < cols && fy < rows)
          sum += double(table[size_t(int(fy) * cols + int(fx))]);
        else
          sum += lo;
      }
      L[i] = sum;
    }
  };
  const size_t n = particles_.size(), t = size_t(std::max(1, options_.threads));
  if (t == 1 || n < 2048) {
    work(0, n);
  } else {
    std::vector<std::thread> pool;
    const size_t chunk = (n + t - 1) / t;
    for (size_t k = 1; k < t; ++k)
      pool.emplace_back(work, std::min(n, k * chunk), std::min(n, (k + 1) * chunk));
    work(0, std::min(n, chunk));
    for (std::thread& th : pool) th.join();
  }
  return L;
}

std::vector<Relocalizer::Cluster> Relocalizer::Clusters(int count) const {
  // The heaviest bin of a (cluster_radius x cluster_radius x cluster_yaw) histogram, then the
  // weighted mean (circular for yaw) of the particles near that bin's mean; those particles are
  // taken out and the next cluster is sought among the rest.
  const double r = options_.cluster_radius, a = options_.cluster_yaw;
  auto key = [&](const Particle& p) {
    const int64_t k = int64_t(std::floor((p.yaw + kPi) / a));
    return CellKey(int64_t(std::floor(p.x / r)), int64_t(std::floor(p.y / r))) * 64u + uint64_t(k);
  };
  std::vector<uint8_t> taken(particles_.size(), 0);
  std::vector<Cluster> out;
  for (int c = 0; c < count; ++c) {
    std::unordered_map<uint64_t, double> bins;
    for (size_t i = 0; i < particles_.size(); ++i)
      if (!taken[i]) bins[key(particles_[i])] += particles_[i].weight;
    if (bins.empty()) break;
    uint64_t best_key = 0;
    double best_w = -1.0;
    for (const auto& [k, w] : bins)
      if (w > best_w || (w == best_w && k < best_key)) best_key = k, best_w = w;
    double sx = 0, sy = 0, sc = 0, ss = 0, sw = 0;
    for (size_t i = 0; i < particles_.size(); ++i) {
      const Particle& p = particles_[i];
      if (taken[i] || key(p) != best_key) continue;
      sx += p.weight * p.x, sy += p.weight * p.y, sc += p.weight * std::cos(p.yaw);
      ss += p.weight * std::sin(p.yaw), sw += p.weight;
    }
    const PlanarPose centre{sx / sw, sy / sw, std::atan2(ss, sc)};
    sx = sy = sc = ss = sw = 0;
    for (size_t i = 0; i < particles_.size(); ++i) {
      const Particle& p = particles_[i];
      if (taken[i] || std::hypot(p.x - centre.x, p.y - centre.y) > r ||
          std::abs(WrapAngle(p.yaw - centre.yaw)) > a)
        continue;
      taken[i] = 1;
      sx += p.weight * p.x, sy += p.weight * p.y, sc += p.weight * std::cos(p.yaw);
      ss += p.weight * std::sin(p.yaw), sw += p.weight;
    }
    out.push_back({sw > 0 ? PlanarPose{sx / sw, sy / sw, std::atan2(ss, sc)} : centre, sw});
  }
  return out;
}

ScanAgreement Relocalizer::AgreementOfSearch(const PlanarPose& now) const {
  // Frame k's pose: now * (odometry_now^-1 * odometry_k), then the best yaw tweak per frame.
  const double c0 = std::cos(odometry_.yaw), s0 = std::sin(odometry_.yaw);
  const int steps = int(std::round(Rad2Deg(options_.verify_frame_yaw)));
  const double near = options_.agreement.explained_distance;
  ScanAgreement total;
  for (const Seen& f : history_) {
    const double dx = f.odometry.x - odometry_.x, dy = f.odometry.y - odometry_.y;
    const double rx = c0 * dx + s0 * dy, ry = -s0 * dx + c0 * dy;  // in the current frame
    const double c = std::cos(now.yaw), s = std::sin(now.yaw);
    PlanarPose at{now.x + c * rx - s * ry, now.y + s * rx + c * ry,
                  now.yaw + WrapAngle(f.odometry.yaw - odometry_.yaw)};
    const double base_yaw = at.yaw;
    size_t best = 0;
    for (int k = -steps; k <= steps; ++k) {
      const PlanarPose tweaked{at.x, at.y, base_yaw + Deg2Rad(double(k))};
      const size_t n = CountExplained(field_, f.beams, tweaked, near);
      if (n > best) best = n, at.yaw = tweaked.yaw;
    }
    total += CheckScan(field_, solid_, f.beams, at, options_.agreement);
  }
  return total;
}

void Relocalizer::Resample(size_t count, double inject_share, size_t* injected) {
  std::vector<double> w(particles_.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = particles_[i].weight;
  const size_t random = size_t(std::floor(inject_share * double(count)));
  const std::vector<size_t> idx = LowVarianceResample(w, count - random, rng_.Uniform());
  std::vector<Particle> next;
  next.reserve(count);
  for (size_t i : idx) {
    Particle p = particles_[i];
    p.x += options_.jitter_xy * rng_.Normal();
    p.y += options_.jitter_xy * rng_.Normal();
    p.yaw = WrapAngle(p.yaw + options_.jitter_yaw * rng_.Normal());
    next.push_back(p);
  }
  for (size_t k = 0; k < random; ++k) next.push_back(RandomFreeParticle());
  for (Particle& p : next) p.weight = 1.0 / double(count);
  particles_ = std::move(next);
  *injected = random;
}

RelocalizationStep Relocalizer::Update(const Measurement& m, const OdometryReading& since_last) {
  const auto t0 = Clock::now();
  RelocalizationStep step;
  if (frames_ > 0) {
    ApplyMotion(since_last);
    odometry_ = Compose(odometry_, since_last.distance, since_last.turn);
  }
  const std::vector<Eigen::Vector2d> beams = ScanBeams(m, sensor_pitch_, options_.beams);
  step.beams = beams.size();
  step.particles = particles_.size();
  auto finish = [&]() {
    step.compute_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return step;
  };
  if (beams.size() < 3) {
    step.status = RelocalizationStatus::kNoData;
    step.message = "fewer than 3 beams in the height band";
    step.estimate = best_;
    return finish();
  }
  ++frames_;
  history_.push_back({beams, odometry_});

  // Weights: w_i <- w_i * p(z | x_i)^(effective_beams / n) (tempered likelihood field).
  const std::vector<double> L = ScanLogLikelihoods(beams);
  const double n = double(beams.size()), tau = options_.effective_beams / n;
  double max_lw = -1e300, w_avg = 0.0;
  std::vector<double> lw(L.size());
  for (size_t i = 0; i < L.size(); ++i) {
    lw[i] = std::log(particles_[i].weight) + tau * L[i];
    max_lw = std::max(max_lw, lw[i]);
    w_avg += std::exp(L[i] / n);  // per-beam geometric mean likelihood, scale-free
  }
  w_avg /= double(L.size());
  double total = 0.0;
  for (size_t i = 0; i < L.size(); ++i) total += (particles_[i].weight = std::exp(lw[i] - max_lw));
  for (Particle& p : particles_) p.weight /= total;

  // Augmented MCL (Table 8.3): short- and long-term averages of the measurement likelihood.
  if (frames_ == 1) w_slow_ = w_fast_ = w_avg;
  w_slow_ += options_.alpha_slow * (w_avg - w_slow_);
  w_fast_ += options_.alpha_fast * (w_avg - w_fast_);
  step.mean_likelihood = w_avg;
  step.w_slow = w_slow_;
  step.w_fast = w_fast_;
  step.likelihood_collapsed = w_fast_ < 0.5 * w_slow_;

  const std::vector<Cluster> clusters = Clusters(std::max(1, options_.hypotheses_checked));
  step.estimate = clusters[0].pose;
  step.cluster_mass = clusters[0].mass;
  best_ = step.estimate;
  step.status = RelocalizationStatus::kSearching;
  char buf[200];
  std::snprintf(buf, sizeof buf, "best cluster holds %.0f %% of the weight",
                100 * clusters[0].mass);
  step.message = buf;

  if (frames_ >= options_.min_frames) {
    // Pre-check the clusters with the whole search's scans; ICP on the best explained one.
    int pick = -1;
    double pick_score = -1e9;
    ScanAgreement pre;
    for (size_t k = 0; k < clusters.size(); ++k) {
      if (k > 0 && clusters[k].mass < 0.02) break;
      const ScanAgreement e = AgreementOfSearch(clusters[k].pose);
      const double score = e.explained_share() - 3.0 * e.contradicted_share();
      if (score > pick_score) pick_score = score, pick = int(k), pre = e;
    }
    // ICP only for a cluster that already nearly passes (ICP costs more than the rest).
    std::snprintf(buf, sizeof buf,
                  "best cluster holds %.0f %%; cluster %d explains %.1f %%, contradicts %.1f %%",
                  100 * clusters[0].mass, pick, 100 * pre.explained_share(),
                  100 * pre.contradicted_share());
    step.message = buf;
    if (pre.explained_share() >= options_.verify_min_explained - 0.1 &&
        pre.contradicted_share() <= 2.0 * options_.verify_max_contradicted + 0.02) {
      const PlanarPose start = clusters[size_t(pick)].pose;
      Pose guess;
      guess.position = {start.x, start.y, sensor_height_};
      guess.yaw = start.yaw;
      guess.pitch = sensor_pitch_;
      const std::vector<Eigen::Vector3d> source =
          localization::VoxelDownsample(BackProject(m), options_.icp_voxel);
      localization::RegistrationOptions ro;
      ro.convergence.max_correspondence_distance = options_.icp_max_correspondence;
      ro.threads = options_.threads;
      step.icp = localization::Register(source, *target_, guess.ToIsometry(), ro);
      step.icp_run = true;
      const Pose refined = Pose::FromIsometry(step.icp.pose);
      const double shift =
          std::hypot(refined.position.x() - start.x, refined.position.y() - start.y);
      const double turn = std::abs(WrapAngle(refined.yaw - start.yaw));
      const PlanarPose refined_planar{refined.position.x(), refined.position.y(), refined.yaw};
      const ScanAgreement e = AgreementOfSearch(refined_planar);
      step.explained = e.explained_share();
      step.contradicted = e.contradicted_share();
      const bool ok = step.explained >= options_.verify_min_explained &&
                      step.contradicted <= options_.verify_max_contradicted &&
                      step.icp.fitness >= options_.verify_min_fitness &&
                      step.icp.inlier_rmse <= options_.verify_max_rmse &&
                      shift <= options_.verify_max_shift && turn <= options_.verify_max_turn;
      std::snprintf(buf, sizeof buf,
                    "cluster %d (%.0f %%): explained %.1f %%, contradicted %.1f %% of %zu frames, "
                    "ICP fitness "
                    "%.2f, RMSE %.3f m, shift %.2f m, turn %.1f deg: %s",
                    pick, 100 * clusters[size_t(pick)].mass, 100 * step.explained,
                    100 * step.contradicted, history_.size(), step.icp.fitness,
                    step.icp.inlier_rmse, shift, Rad2Deg(turn), ok ? "verified" : "refused");
      step.message = buf;
      if (ok) {
        found_ = true;
        best_ = refined_planar;
        step.estimate = best_;
        step.status = RelocalizationStatus::kFound;
      }
    }
  }

  const double inject =
      frames_ == 1 ? 0.0 : std::clamp(1.0 - w_fast_ / w_slow_, 0.0, options_.max_injection);
  Resample(size_t(options_.particles), inject, &step.injected);
  return finish();
}

}  // namespace ceilsim::relocalization
