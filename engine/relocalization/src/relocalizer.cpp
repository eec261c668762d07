#include "ceilsim/relocalization/relocalizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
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
  Require(free_reach >= 0 && finite(free_reach), "free_reach", free_reach, ">= 0");
  Require(finite(floor_max_z), "floor_max_z", floor_max_z, "finite");
  Require(initial_particles >= 1, "initial_particles", initial_particles, ">= 1");
  Require(particles >= 1, "particles", particles, ">= 1");
  for (double sigma : anneal_sigma)
    Require(sigma > 0 && finite(sigma), "anneal_sigma", sigma, "> 0 (each)");
  Require(probe_hit > 0 && probe_hit <= 1, "probe_hit", probe_hit, "in (0, 1]");
  Require(probe_min_range >= 0.3 && finite(probe_min_range), "probe_min_range", probe_min_range,
          ">= 0.3");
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
  Require(min_cluster_mass >= 0 && min_cluster_mass <= 1, "min_cluster_mass", min_cluster_mass,
          "in [0, 1]");
  Require(refine_radius >= 0 && finite(refine_radius), "refine_radius", refine_radius, ">= 0");
  Require(refine_turn >= 0 && refine_turn <= kPi, "refine_turn", refine_turn, "in [0, pi]");
  Require(contradiction_weight >= 0 && finite(contradiction_weight), "contradiction_weight",
          contradiction_weight, ">= 0");
  Require(found_min_view >= 0 && found_min_view <= 2 * kPi, "found_min_view", found_min_view,
          "in [0, 2 pi]");
  Require(found_min_mass >= 0 && found_min_mass <= 1, "found_min_mass", found_min_mass,
          "in [0, 1]");
  Require(unique_margin >= 0 && finite(unique_margin), "unique_margin", unique_margin, ">= 0");
  Require(sustained_margin >= 0 && finite(sustained_margin), "sustained_margin", sustained_margin,
          ">= 0");
  Require(distinct_distance > 0 && finite(distinct_distance), "distinct_distance",
          distinct_distance, "> 0");
  Require(distinct_turn > 0 && distinct_turn <= kPi, "distinct_turn", distinct_turn, "in (0, pi]");
  Require(verify_beams >= 3, "verify_beams", verify_beams, ">= 3");
  Require(min_frames >= 1, "min_frames", min_frames, ">= 1");
  Require(icp_voxel > 0 && finite(icp_voxel), "icp_voxel", icp_voxel, "> 0");
  Require(icp_degeneracy_threshold >= 0 && finite(icp_degeneracy_threshold),
          "icp_degeneracy_threshold", icp_degeneracy_threshold, ">= 0");
  Require(icp_max_range > 0 && finite(icp_max_range), "icp_max_range", icp_max_range, "> 0");
  Require(icp_fine_correspondence > 0 && finite(icp_fine_correspondence), "icp_fine_correspondence",
          icp_fine_correspondence, "> 0");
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
  density.Validate();
  Require(verify_min_explained >= 0 && verify_min_explained <= 1, "verify_min_explained",
          verify_min_explained, "in [0, 1]");
  Require(verify_frame_yaw >= 0 && verify_frame_yaw <= kPi, "verify_frame_yaw", verify_frame_yaw,
          "in [0, pi]");
  Require(hypotheses_checked >= 1, "hypotheses_checked", hypotheses_checked, ">= 1");
  Require(verify_max_contradicted >= 0 && verify_max_contradicted <= 1, "verify_max_contradicted",
          verify_max_contradicted, "in [0, 1]");
  Require(prior_radius >= 0 && finite(prior_radius), "prior_radius", prior_radius, ">= 0");
  Require(prior_turn >= 0 && prior_turn <= kPi, "prior_turn", prior_turn, "in [0, pi]");
  Require(threads >= 1, "threads", threads, ">= 1");
}

Relocalizer::Relocalizer(const std::vector<Eigen::Vector3d>& map_points, double sensor_height,
                         double sensor_pitch, const RelocalizerOptions& options)
    : Relocalizer(PointCloud{map_points, {}, {}, {}, {}, {}}, sensor_height, sensor_pitch,
                  options) {}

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
  {
    std::vector<Eigen::Vector2d> repeated;
    for (size_t i = 0; i < band.size(); ++i)
      if (!counted || band_counts[i] >= uint32_t(options_.solid.min_observations))
        repeated.push_back(band[i]);
    density_ = DensityField(repeated.empty() ? band : repeated, options_.density);
  }
  {
    // The agreement's obstacles: the band points seen repeatedly. Points seen once are mostly
    // depth noise and mixed pixels, and they are everywhere: on the default map, 2431 of the
    // 2563 band points inside the south-west room's free space were seen once, in 1105 of its
    // ~6300 cells of 0.05 m, so a beam ending anywhere in free space found one within 0.1 m
    // about 9 times in 10 and counted as explained, at a wrong place as at the truth.
    std::vector<Eigen::Vector2d> repeated;
    for (size_t i = 0; i < band.size(); ++i)
      if (counted && band_counts[i] >= uint32_t(options_.solid.min_observations))
        repeated.push_back(band[i]);
    explain_field_ = repeated.empty() || !options_.explain_by_repeated
                         ? field_
                         : LikelihoodField(repeated, options_.field);
  }
  for (double sigma : options_.anneal_sigma) annealed_.push_back(field_.WithSigma(sigma));

  // Free space: cells whose centre keeps half the robot's radius from the SOLID cells (noise in
  // free space must not forbid the true pose; a noisy map holds its walls thick, so the full
  // radius would forbid poses near them) and that are reached from a floor-evidence cell
  // (dilated by one) within free_reach over such clear cells that also keep that distance from
  // every band point and are enclosed by solid cells (4-neighbour breadth-first search; the
  // sparse points of a wall that are not solid still stop it): the camera sees the floor only
  // from a metre or so on, so a corner the mapping passed by holds no floor point although the
  // robot can stand there. Without floor points, every clear cell of the field.
  const std::vector<Eigen::Vector2d> solid_centres = solid_.Centres();
  if (solid_centres.empty()) throw InputError("relocalization: the map has no solid cell");
  const LikelihoodField clearance(solid_centres, options_.field);
  const double s = options_.free_cell;
  std::unordered_set<uint64_t> floor;  // (a wall's foot, at a solid cell, is not floor)
  for (const Eigen::Vector3d& p : map_points)
    if (p.z() < options_.floor_max_z && p.z() < sensor_height - options_.beams.band.below &&
        clearance.Distance(p.x(), p.y()) > 1.5 * field_.resolution())
      floor.insert(CellKey(int64_t(std::floor(p.x() / s)), int64_t(std::floor(p.y() / s))));
  const Eigen::Vector2d lo = field_.origin();
  const Eigen::Vector2d hi =
      lo + field_.resolution() * Eigen::Vector2d(field_.cols(), field_.rows());
  const int64_t x0 = int64_t(std::floor(lo.x() / s)), x1 = int64_t(std::ceil(hi.x() / s));
  const int64_t y0 = int64_t(std::floor(lo.y() / s)), y1 = int64_t(std::ceil(hi.y() / s));
  const int64_t nx = x1 - x0, ny = y1 - y0;
  std::vector<int> steps(size_t(nx * ny), -1);  // cells from the floor evidence, -1: not reached
  std::vector<uint8_t> clear(size_t(nx * ny), 0);
  std::vector<size_t> queue;
  for (int64_t iy = y0; iy < y1; ++iy)
    for (int64_t ix = x0; ix < x1; ++ix) {
      const size_t c = size_t((iy - y0) * nx + (ix - x0));
      const Eigen::Vector2d centre((double(ix) + 0.5) * s, (double(iy) + 0.5) * s);
      if (!(clearance.Distance(centre.x(), centre.y()) >= 0.5 * options_.robot_radius)) continue;
      clear[c] = 1;
      bool floor_near = floor.empty();
      for (int dy = -1; dy <= 1 && !floor_near; ++dy)
        for (int dx = -1; dx <= 1 && !floor_near; ++dx)
          floor_near = floor.count(CellKey(ix + dx, iy + dy)) > 0;
      if (floor_near) steps[c] = 0, queue.push_back(c);
    }
  const int reach = int(std::floor(options_.free_reach / s + 1e-9));
  // Inside the map: a ray in each of 8 directions meets a solid cell before the grid's edge
  // (wall-foot points behind an outer wall look like floor; outside, nothing encloses them).
  auto enclosed = [&](double x, double y) {
    const double step = 0.5 * field_.resolution();
    for (int k = 0; k < 8; ++k) {
      const double c = std::cos(k * kPi / 4), sn = std::sin(k * kPi / 4);
      bool hit = false;
      for (double t = step; !hit; t += step) {
        const double px = x + t * c, py = y + t * sn;
        if (field_.Cell(px, py) < 0) return false;
        hit = solid_.Solid(px, py);
      }
    }
    return true;
  };
  std::vector<size_t> blocked;
  for (size_t head = 0; head < queue.size(); ++head) {
    const size_t c = queue[head];
    if (steps[c] >= reach) continue;
    const int64_t cx = int64_t(c) % nx, cy = int64_t(c) / nx;
    const int64_t d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& k : d) {
      const int64_t x = cx + k[0], y = cy + k[1];
      if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
      const size_t n = size_t(y * nx + x);
      if (!clear[n] || steps[n] >= 0) continue;
      const double cx_m = (double(x + x0) + 0.5) * s, cy_m = (double(y + y0) + 0.5) * s;
      if (!(field_.Distance(cx_m, cy_m) >= 0.5 * options_.robot_radius) || !enclosed(cx_m, cy_m)) {
        steps[n] = reach;  // visited, not free, not expanded
        blocked.push_back(n);
        continue;
      }
      steps[n] = steps[c] + 1;
      queue.push_back(n);
    }
  }
  for (size_t c : blocked) steps[c] = -1;
  for (int64_t iy = y0; iy < y1; ++iy)
    for (int64_t ix = x0; ix < x1; ++ix)
      if (steps[size_t((iy - y0) * nx + (ix - x0))] >= 0)
        free_cells_.emplace_back(double(ix) * s, double(iy) * s);
  if (free_cells_.empty())
    throw InputError("relocalization: the map has no free cell at least robot_radius = " +
                     std::to_string(options_.robot_radius) + " / 2 m from its solid cells");

  localization::TargetIndexOptions to;
  to.threads = options_.threads;
  // The ICP target: voxel centroids of the points seen repeatedly (noise averages out and
  // the mixed-pixel streaks stay out), or of every point when the map has no counts.
  PointCloud repeated;
  const uint32_t need = uint32_t(options_.solid.min_observations);
  for (size_t i = 0; i < map_points.size(); ++i)
    if (!counted || map.counts[i] >= need) repeated.points.push_back(map_points[i]);
  if (repeated.points.size() < 3) repeated.points = map_points;
  target_ = std::make_unique<localization::TargetIndex>(
      localization::VoxelDownsampleCentroids(repeated, options_.icp_voxel).points,
      std::vector<Eigen::Vector3d>{}, to);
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
  tracked_.clear();
  lead_ = SustainedLead({options_.unique_margin, options_.sustained_margin,
                         options_.distinct_distance, options_.distinct_turn});
  looked_.assign(72, 0);
  odometry_ = {};
  has_prior_ = false;
  prior_ = {};
  SpreadUniform(size_t(options_.initial_particles), &particles_);
}

void Relocalizer::SetPrior(const PlanarPose& belief) {
  has_prior_ = true;
  prior_ = belief;
}

PlanarPose Relocalizer::BestNearPrior(ScanAgreement* agreement) const {
  *agreement = {};
  if (!has_prior_ || history_.empty()) return prior_;
  const std::vector<double> tweaks = BestTweaks(prior_, false, false);
  struct Scored {
    PlanarPose pose;
    double l;
  };
  std::vector<Scored> top;  // the 3 best distinct lattice poses (0.3 m or 6 deg apart)
  const double step = 0.1, yaw_step = Deg2Rad(2.0);
  const int n = int(std::floor(options_.prior_radius / step + 1e-9));
  const int nyaw = int(std::floor(options_.prior_turn / yaw_step + 1e-9));
  for (int a = -nyaw; a <= nyaw; ++a)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        if (std::hypot(i * step, j * step) > options_.prior_radius + 1e-9) continue;
        const PlanarPose p{prior_.x + i * step, prior_.y + j * step,
                           WrapAngle(prior_.yaw + a * yaw_step)};
        const Scored c{p, SearchLogLikelihood(p, tweaks)};
        auto close = [&](const Scored& o) {
          return std::hypot(o.pose.x - p.x, o.pose.y - p.y) < 0.3 &&
                 std::abs(WrapAngle(o.pose.yaw - p.yaw)) < Deg2Rad(6.0);
        };
        auto it = std::find_if(top.begin(), top.end(), close);
        if (it != top.end()) {
          if (c.l > it->l) *it = c;
        } else if (top.size() < 3) {
          top.push_back(c);
        } else {
          auto worst = std::min_element(top.begin(), top.end(),
                                        [](const Scored& x, const Scored& y) { return x.l < y.l; });
          if (c.l > worst->l) *worst = c;
        }
      }
  std::stable_sort(top.begin(), top.end(),
                   [](const Scored& x, const Scored& y) { return x.l > y.l; });
  PlanarPose best = prior_;
  double best_score = -1e300;
  for (const Scored& c : top) {
    const PlanarPose p = RefineByScans(c.pose, true);
    const ScanAgreement g = AgreementOfSearch(p);
    const double score =
        g.explained_share() - options_.contradiction_weight * g.contradicted_share();
    if (score > best_score) best_score = score, best = p, *agreement = g;
  }
  return best;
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
    const LikelihoodField& field, const std::vector<Eigen::Vector2d>& beams) const {
  // Negative information: free-space probes on every 2nd beam longer than probe_min_range,
  // at 1/3 and 2/3 of the way to 0.3 m before its end; each one in a solid cell multiplies
  // the beam model by probe_hit.
  std::vector<Eigen::Vector2d> probes;
  for (size_t k = 0; k < beams.size(); k += 2) {
    const double r = beams[k].norm();
    if (r < options_.probe_min_range) continue;
    for (double f : {1.0 / 3.0, 2.0 / 3.0}) probes.push_back(beams[k] * (f * (r - 0.3) / r));
  }
  const double log_probe = std::log(options_.probe_hit);
  std::vector<double> L(particles_.size());
  const float* table = field.log_table();
  const double lo = field.log_outside();
  const double ox = field.origin().x(), oy = field.origin().y(), inv = 1.0 / field.resolution();
  const int cols = field.cols(), rows = field.rows();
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
      for (const Eigen::Vector2d& q : probes)
        if (solid_.Solid(p.x + c * q.x() - s * q.y(), p.y + s * q.x() + c * q.y()))
          sum += log_probe;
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
  // taken out (their weight leaves their bins) and the next cluster is sought among the rest.
  const double r = options_.cluster_radius, a = options_.cluster_yaw;
  const size_t n = particles_.size();
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  for (size_t i = 0; i < n; ++i) {
    const Particle& p = particles_[i];
    const int64_t k = int64_t(std::floor((p.yaw + kPi) / a));
    keyed[i] = {
        CellKey(int64_t(std::floor(p.x / r)), int64_t(std::floor(p.y / r))) * 64u + uint64_t(k),
        uint32_t(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<uint32_t> bin_of(n);
  std::vector<double> bin_weight;  // bins in ascending key order: a tie keeps the smaller key
  for (size_t j = 0; j < n; ++j) {
    if (j == 0 || keyed[j].first != keyed[j - 1].first) bin_weight.push_back(0.0);
    bin_of[keyed[j].second] = uint32_t(bin_weight.size() - 1);
    bin_weight.back() += particles_[keyed[j].second].weight;
  }
  std::vector<uint8_t> taken(n, 0);
  std::vector<Cluster> out;
  const double r2 = r * r;
  for (int c = 0; c < count; ++c) {
    size_t best = 0;
    for (size_t b = 1; b < bin_weight.size(); ++b)
      if (bin_weight[b] > bin_weight[best]) best = b;
    if (bin_weight.empty() || !(bin_weight[best] > 0)) break;
    double sx = 0, sy = 0, sc = 0, ss = 0, sw = 0;
    for (size_t i = 0; i < n; ++i) {
      const Particle& p = particles_[i];
      if (taken[i] || bin_of[i] != best) continue;
      sx += p.weight * p.x, sy += p.weight * p.y, sc += p.weight * std::cos(p.yaw);
      ss += p.weight * std::sin(p.yaw), sw += p.weight;
    }
    const PlanarPose centre{sx / sw, sy / sw, std::atan2(ss, sc)};
    sx = sy = sc = ss = sw = 0;
    for (size_t i = 0; i < n; ++i) {
      const Particle& p = particles_[i];
      const double dx = p.x - centre.x, dy = p.y - centre.y;
      if (taken[i] || dx * dx + dy * dy > r2 || std::abs(WrapAngle(p.yaw - centre.yaw)) > a)
        continue;
      taken[i] = 1;
      bin_weight[bin_of[i]] -= p.weight;
      sx += p.weight * p.x, sy += p.weight * p.y, sc += p.weight * std::cos(p.yaw);
      ss += p.weight * std::sin(p.yaw), sw += p.weight;
    }
    bin_weight[best] = 0.0;  // rounding must not bring it back
    out.push_back({sw > 0 ? PlanarPose{sx / sw, sy / sw, std::atan2(ss, sc)} : centre, sw});
  }
  return out;
}

PlanarPose Relocalizer::FramePose(const Seen& f, const PlanarPose& now) const {
  // now * (odometry_now^-1 * odometry_k)
  const double c0 = std::cos(odometry_.yaw), s0 = std::sin(odometry_.yaw);
  const double dx = f.odometry.x - odometry_.x, dy = f.odometry.y - odometry_.y;
  const double rx = c0 * dx + s0 * dy, ry = -s0 * dx + c0 * dy;  // in the current frame
  const double c = std::cos(now.yaw), s = std::sin(now.yaw);
  return {now.x + c * rx - s * ry, now.y + s * rx + c * ry,
          now.yaw + WrapAngle(f.odometry.yaw - odometry_.yaw)};
}

namespace {

double ScanLogLikelihood(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& beams,
                         const PlanarPose& at) {
  const double c = std::cos(at.yaw), s = std::sin(at.yaw);
  double sum = 0.0;
  for (const Eigen::Vector2d& b : beams)
    sum += field.LogLikelihood(at.x + c * b.x() - s * b.y(), at.y + s * b.x() + c * b.y());
  return sum;
}

}  // namespace

std::vector<double> Relocalizer::BestTweaks(const PlanarPose& now, bool free_current,
                                            bool on_density) const {
  // The frames' turn errors form a chain: each turn adds Gaussian noise (the motion model's
  // motion_turn_sigma), so the most probable tweaks given the scans are a Viterbi path over
  // tweak values in 0.5 deg steps within +-verify_frame_yaw. Emission: the frame's tempered
  // log-likelihood (or log density on its dense scan) at its tweak. The current frame's tweak
  // is 0 (it defines `now`) unless free_current: then it is the yaw correction of `now`.
  const size_t n = history_.size();
  const double step = Deg2Rad(0.5);
  const int half = int(std::floor(options_.verify_frame_yaw / step + 1e-9)), states = 2 * half + 1;
  std::vector<double> tweaks(n, 0.0);
  if (n == 0 || (n == 1 && !free_current)) return tweaks;
  std::vector<double> cost(static_cast<size_t>(states)), next(static_cast<size_t>(states));
  std::vector<int> from(n * size_t(states), 0);
  auto emission = [&](size_t k, int j) {
    const Seen& f = history_[k];
    PlanarPose at = FramePose(f, now);
    at.yaw += (j - half) * step;
    const std::vector<Eigen::Vector2d>& beams = on_density ? f.dense : f.beams;
    const double tau = options_.effective_beams / double(std::max<size_t>(1, beams.size()));
    if (!on_density) return -tau * ScanLogLikelihood(field_, beams, at);
    const double c = std::cos(at.yaw), s = std::sin(at.yaw);
    double sum = 0.0;
    for (const Eigen::Vector2d& b : beams)
      sum += density_.LogDensity(at.x + c * b.x() - s * b.y(), at.y + s * b.x() + c * b.y());
    return -tau * sum;
  };
  auto sigma = [&](size_t k) {  // of the turn error between frames k and k + 1
    const double turn =
        std::abs(WrapAngle(history_[k + 1].odometry.yaw - history_[k].odometry.yaw));
    return std::max(options_.motion_turn_sigma * turn, Deg2Rad(0.25));
  };
  auto fixed = [&](size_t k, int j) { return k + 1 == n && !free_current && j != half; };
  for (int j = 0; j < states; ++j) cost[size_t(j)] = fixed(0, j) ? 1e300 : emission(0, j);
  for (size_t k = 1; k < n; ++k) {
    const double s = sigma(k - 1), inv2s2 = 1.0 / (2.0 * s * s);
    const bool last_fixed = k + 1 == n && !free_current;
    for (int j = 0; j < states; ++j) {
      if (fixed(k, j)) {
        next[size_t(j)] = 1e300;
        continue;
      }
      double best = 1e300;
      int arg = 0;
      for (int i = 0; i < states; ++i) {
        const double d = (i - j) * step, c = cost[size_t(i)] + d * d * inv2s2;
        if (c < best) best = c, arg = i;
      }
      from[k * size_t(states) + size_t(j)] = arg;
      next[size_t(j)] = best + (last_fixed ? 0.0 : emission(k, j));
    }
    std::swap(cost, next);
  }
  int j = half;  // the current frame's state: the best one when free
  if (free_current)
    for (int i = 0; i < states; ++i)
      if (cost[size_t(i)] < cost[size_t(j)]) j = i;
  tweaks[n - 1] = (j - half) * step;
  for (size_t k = n - 1; k > 0; --k) {
    j = from[k * size_t(states) + size_t(j)];
    tweaks[k - 1] = (j - half) * step;
  }
  return tweaks;
}

double Relocalizer::SearchLogLikelihood(const PlanarPose& now,
                                        const std::vector<double>& tweaks) const {
  double sum = 0.0;
  for (size_t k = 0; k < history_.size(); ++k) {
    PlanarPose at = FramePose(history_[k], now);
    at.yaw += tweaks[k];
    sum += ScanLogLikelihood(field_, history_[k].beams, at);
  }
  return sum;
}

PlanarPose Relocalizer::RefineByScans(const PlanarPose& start, bool coarse) const {
  // Exhaustive search on a coarse lattice, then on a fine one around the best (Olson 2009),
  // the frames' yaw tweaks chosen anew before each.
  PlanarPose best = start;
  const struct {
    double xy, yaw, radius, turn;
  } levels[] = {{0.05, Deg2Rad(1.0), options_.refine_radius, options_.refine_turn},
                {0.02, Deg2Rad(0.5), 0.04, Deg2Rad(1.0)}};
  for (const auto& level : levels) {
    if (!coarse && &level == &levels[0]) continue;
    std::vector<double> tweaks = BestTweaks(best, true, false);  // with the yaw of `best`
    best.yaw = WrapAngle(best.yaw + tweaks.back());
    for (double& t : tweaks) t -= tweaks.back();
    const int nxy = int(std::floor(level.radius / level.xy + 1e-9));
    const int nyaw = int(std::floor(level.turn / level.yaw + 1e-9));
    const PlanarPose centre = best;
    double best_l = SearchLogLikelihood(centre, tweaks);
    for (int a = -nyaw; a <= nyaw; ++a)
      for (int j = -nxy; j <= nxy; ++j)
        for (int i = -nxy; i <= nxy; ++i) {
          const PlanarPose p{centre.x + i * level.xy, centre.y + j * level.xy,
                             WrapAngle(centre.yaw + a * level.yaw)};
          const double l = SearchLogLikelihood(p, tweaks);
          if (l > best_l) best_l = l, best = p;
        }
  }
  return best;
}

PlanarPose Relocalizer::RefineOnDensity(const PlanarPose& start) const {
  // The same search, finer, on the point density with every frame's dense scan.
  PlanarPose best = start;
  std::vector<double> tweaks = BestTweaks(start, true, true);
  best.yaw = WrapAngle(best.yaw + tweaks.back());
  for (double& t : tweaks) t -= tweaks.back();
  auto score = [&](const PlanarPose& now) {
    double sum = 0.0;
    for (size_t k = 0; k < history_.size(); ++k) {
      PlanarPose at = FramePose(history_[k], now);
      at.yaw += tweaks[k];
      const double c = std::cos(at.yaw), s = std::sin(at.yaw);
      for (const Eigen::Vector2d& b : history_[k].dense)
        sum += density_.LogDensity(at.x + c * b.x() - s * b.y(), at.y + s * b.x() + c * b.y());
    }
    return sum;
  };
  for (const double step : {0.02, 0.01}) {
    const double yaw_step = Deg2Rad(25.0 * step);  // 0.5 deg, then 0.25 deg
    const PlanarPose centre = best;
    double best_s = score(centre);
    for (int a = -2; a <= 2; ++a)
      for (int j = -2; j <= 2; ++j)
        for (int i = -2; i <= 2; ++i) {
          const PlanarPose p{centre.x + i * step, centre.y + j * step,
                             WrapAngle(centre.yaw + a * yaw_step)};
          const double v = score(p);
          if (v > best_s) best_s = v, best = p;
        }
  }
  return best;
}

ScanAgreement Relocalizer::AgreementWithTweaks(const PlanarPose& now,
                                               const std::vector<double>& tweaks) const {
  ScanAgreement total;
  for (size_t k = 0; k < history_.size(); ++k) {
    PlanarPose at = FramePose(history_[k], now);
    at.yaw += tweaks[k];
    total += CheckScan(explain_field_, solid_, history_[k].dense, at, options_.agreement);
  }
  return total;
}

ScanAgreement Relocalizer::AgreementOfSearch(const PlanarPose& now) const {
  return AgreementWithTweaks(now, BestTweaks(now, false, false));
}

std::vector<ScanAgreement> Relocalizer::AgreementPerFrame(const PlanarPose& now) const {
  const std::vector<double> tweaks = BestTweaks(now, false, false);
  std::vector<ScanAgreement> out;
  for (size_t k = 0; k < history_.size(); ++k) {
    PlanarPose at = FramePose(history_[k], now);
    at.yaw += tweaks[k];
    out.push_back(CheckScan(explain_field_, solid_, history_[k].dense, at, options_.agreement));
  }
  return out;
}

bool Relocalizer::InFreeSpace(double x, double y) const {
  const double s = options_.free_cell;
  for (const Eigen::Vector2d& c : free_cells_)
    if (x >= c.x() && x < c.x() + s && y >= c.y() && y < c.y() + s) return true;
  return false;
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
    for (PlanarPose& t : tracked_) t = Compose(t, since_last.distance, since_last.turn);
    if (has_prior_) prior_ = Compose(prior_, since_last.distance, since_last.turn);
    lead_.Move(since_last.distance, since_last.turn);
  }
  ScanBeamOptions dense_options = options_.beams;  // the agreement's scan, and the filter's
  dense_options.max_beams = std::max(options_.verify_beams, options_.beams.max_beams);
  std::vector<Eigen::Vector2d> dense = ScanBeams(m, sensor_pitch_, dense_options);
  const std::vector<Eigen::Vector2d> beams = SpreadOverBearing(dense, options_.beams.max_beams);
  dense = SpreadOverBearing(dense, options_.verify_beams);
  step.beams = beams.size();
  step.particles = particles_.size();
  auto finish = [&]() {
    step.compute_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return step;
  };
  {  // where the camera has looked (5 deg bins in the search's odometry frame), with data or
     // not: a frame without beams in the band faces a wall nearer than the sensor's range
    const double half = 0.5 * m.intrinsics.hfov, bin = Deg2Rad(5.0);
    for (double a = -half; a <= half + 1e-9; a += 0.5 * bin)
      looked_[std::min<size_t>(71, size_t((WrapAngle(odometry_.yaw + a) + kPi) / bin))] = 1;
    step.view = bin * double(std::count(looked_.begin(), looked_.end(), uint8_t(1)));
  }
  if (beams.size() < 3) {
    step.status = RelocalizationStatus::kNoData;
    step.message = "fewer than 3 beams in the height band";
    step.estimate = best_;
    return finish();
  }
  ++frames_;
  history_.push_back({beams, std::move(dense), odometry_});

  // Weights: w_i <- w_i * p(z | x_i)^(effective_beams / n) (tempered likelihood field).
  const std::vector<double> L = ScanLogLikelihoods(
      size_t(frames_) <= annealed_.size() ? annealed_[size_t(frames_ - 1)] : field_, beams);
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
  const auto t_hyp = Clock::now();
  step.filter_ms = std::chrono::duration<double, std::milli>(t_hyp - t0).count();
  step.estimate = clusters[0].pose;
  step.cluster_mass = clusters[0].mass;
  best_ = step.estimate;
  step.status = RelocalizationStatus::kSearching;
  char buf[640];
  std::snprintf(buf, sizeof buf, "best cluster holds %.0f %% of the weight",
                100 * clusters[0].mass);
  step.message = buf;

  {
    // Hypotheses: those kept from the previous frame (moved by the odometry) and the filter's
    // clusters, refined and scored against every scan of the search. Keeping them makes the
    // search robust to the filter losing a mode the likelihood field alone cannot prefer.
    struct Hypothesis {
      PlanarPose pose;
      double mass = 0.0;  // weight share of its cluster (0: kept from the previous frame)
      ScanAgreement agreement;
      double score = 0.0;
    };
    std::vector<Hypothesis> hyp;
    const double r2 = options_.cluster_radius * options_.cluster_radius;
    auto near = [&](const PlanarPose& a, const PlanarPose& b) {
      const double dx = a.x - b.x, dy = a.y - b.y;
      return dx * dx + dy * dy <= r2 && std::abs(WrapAngle(a.yaw - b.yaw)) <= options_.cluster_yaw;
    };
    auto add = [&](const PlanarPose& start, bool coarse, double mass) {
      Hypothesis h;
      h.pose = RefineByScans(start, coarse);
      for (Hypothesis& o : hyp)
        if (near(o.pose, h.pose)) {  // one hypothesis per place: the better fitting
          if (SearchLogLikelihood(h.pose, BestTweaks(h.pose, false, false)) >
              SearchLogLikelihood(o.pose, BestTweaks(o.pose, false, false))) {
            o.pose = h.pose;
            o.agreement = AgreementOfSearch(o.pose);
            o.score = o.agreement.explained_share() -
                      options_.contradiction_weight * o.agreement.contradicted_share();
          }
          return;
        }
      h.mass = mass;
      h.agreement = AgreementOfSearch(h.pose);
      h.score = h.agreement.explained_share() -
                options_.contradiction_weight * h.agreement.contradicted_share();
      hyp.push_back(h);
    };
    for (const PlanarPose& t : tracked_) add(t, false, 0.0);
    for (size_t k = 0; k < clusters.size(); ++k) {
      if (k > 0 && clusters[k].mass < options_.min_cluster_mass) break;
      add(clusters[k].pose, true, clusters[k].mass);
    }
    auto by_score = [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; };
    std::stable_sort(hyp.begin(), hyp.end(), by_score);
    for (Hypothesis& h : hyp) h.mass = 0.0;  // the filter's weight near each refined pose
    for (const Particle& p : particles_)
      for (Hypothesis& h : hyp)
        if (near(h.pose, {p.x, p.y, p.yaw})) {
          h.mass += p.weight;
          break;
        }
    const Hypothesis& top = hyp[0];
    double runner_up = -1.0;
    for (size_t k = 1; k < hyp.size(); ++k) {
      const bool distinct =
          std::hypot(hyp[k].pose.x - top.pose.x, hyp[k].pose.y - top.pose.y) >
              options_.distinct_distance ||
          std::abs(WrapAngle(hyp[k].pose.yaw - top.pose.yaw)) > options_.distinct_turn;
      if (distinct) {
        runner_up = hyp[k].score;
        step.runner_up = hyp[k].pose;
        break;
      }
    }
    tracked_.clear();
    for (const Hypothesis& h : hyp)
      if (int(tracked_.size()) < options_.hypotheses_checked) tracked_.push_back(h.pose);
    step.hypotheses = int(hyp.size());
    step.cluster_mass = top.mass;
    step.best_score = top.score;
    step.runner_up_score = runner_up;
    step.estimate = step.refined = best_ = top.pose;
    step.explained = top.agreement.explained_share();
    step.contradicted = top.agreement.contradicted_share();
    // The lead over the best distinct other, settled at once or over consecutive frames.
    const double lead = top.score - runner_up;
    const bool settled = lead_.Observe(top.pose, lead);
    step.lead_held = lead_.held();
    const bool unique =
        settled && top.mass >= options_.found_min_mass && step.view >= options_.found_min_view;
    const bool agrees = step.explained >= options_.verify_min_explained &&
                        step.contradicted <= options_.verify_max_contradicted;
    std::snprintf(buf, sizeof buf,
                  "%zu hypotheses; best (%.0f %% of the weight) explains %.1f %%, contradicts "
                  "%.1f %% of %zu frames (%.0f deg seen): score %.3f, runner-up %.3f%s",
                  hyp.size(), 100 * top.mass, 100 * step.explained, 100 * step.contradicted,
                  history_.size(), Rad2Deg(step.view), top.score, runner_up,
                  unique ? (lead_.held() ? " (lead held)" : "") : " (not unique)");
    step.message = buf;
    step.hypotheses_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_hyp).count();
    // The robot's belief first: while its surroundings are not contradicted, nothing beyond
    // them is taken (RelocalizerOptions::prior_radius).
    PlanarPose candidate = top.pose;
    bool try_icp = frames_ >= options_.min_frames && unique && agrees;
    if (has_prior_ && frames_ >= options_.min_frames) {
      step.near_prior = BestNearPrior(&step.near_prior_agreement);
      step.near_prior_checked = true;
      const ScanAgreement& na = step.near_prior_agreement;
      if (na.contradicted_share() <= options_.verify_max_contradicted) {
        step.prior_held = true;
        try_icp = na.explained_share() >= options_.verify_min_explained &&
                  step.view >= options_.found_min_view;
        candidate = step.near_prior;
        std::snprintf(buf, sizeof buf,
                      "%s; near the belief (%.2f, %.2f, %.1f deg) explained %.1f %%, "
                      "contradicted %.1f %%: nothing beyond it is taken",
                      step.message.c_str(), step.near_prior.x, step.near_prior.y,
                      Rad2Deg(step.near_prior.yaw), 100 * na.explained_share(),
                      100 * na.contradicted_share());
        step.message = buf;
      }
    }
    if (try_icp) {
      // ICP of the current frame from the refined pose (ICP costs more than the rest). The
      // directions the frame does not constrain (one wall seen) stay at the refined pose,
      // which all the search's frames constrain.
      const auto t_icp = Clock::now();
      const PlanarPose start = RefineOnDensity(candidate);
      step.refined = start;
      Pose guess;
      guess.position = {start.x, start.y, sensor_height_};
      guess.yaw = start.yaw;
      guess.pitch = sensor_pitch_;
      std::vector<Eigen::Vector3d> source;
      for (const Eigen::Vector3d& p : BackProject(m))
        if (p.norm() <= options_.icp_max_range) source.push_back(p);
      source = localization::VoxelDownsample(source, options_.icp_voxel);
      localization::RegistrationOptions ro;
      ro.convergence.max_correspondence_distance = options_.icp_max_correspondence;
      ro.planar = true;
      ro.degeneracy_threshold = options_.icp_degeneracy_threshold;
      ro.convergence.max_iterations = 15;
      ro.threads = options_.threads;
      step.icp = localization::Register(source, *target_, guess.ToIsometry(), ro);
      // Then with a tight radius from there: far outliers no longer pull the pose.
      ro.convergence.max_correspondence_distance = options_.icp_fine_correspondence;
      step.icp = localization::Register(source, *target_, step.icp.pose, ro);
      step.icp_run = true;
      const Pose refined = Pose::FromIsometry(step.icp.pose);
      const double shift =
          std::hypot(refined.position.x() - start.x, refined.position.y() - start.y);
      const double turn = std::abs(WrapAngle(refined.yaw - start.yaw));
      const PlanarPose refined_planar{refined.position.x(), refined.position.y(), refined.yaw};
      step.icp_pose = refined_planar;
      step.icp_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_icp).count();
      // ICP fits the current frame only (its yaw is precise, its position may slide along a
      // wall seen alone): the final pose is the density search of all the frames from it.
      const PlanarPose final_pose = RefineOnDensity(refined_planar);
      const ScanAgreement fa = AgreementOfSearch(final_pose);
      step.explained = fa.explained_share();
      step.contradicted = fa.contradicted_share();
      const bool ok = step.explained >= options_.verify_min_explained &&
                      step.contradicted <= options_.verify_max_contradicted &&
                      step.icp.fitness >= options_.verify_min_fitness &&
                      step.icp.inlier_rmse <= options_.verify_max_rmse &&
                      shift <= options_.verify_max_shift && turn <= options_.verify_max_turn;
      std::snprintf(buf, sizeof buf,
                    "%zu hypotheses, best (%.0f %% of the weight) score %.3f, runner-up %.3f; "
                    "ICP fitness %.2f, RMSE %.3f m, shift %.2f m, turn %.1f deg; explained "
                    "%.1f %%, contradicted %.1f %% of %zu frames: %s",
                    hyp.size(), 100 * top.mass, top.score, runner_up, step.icp.fitness,
                    step.icp.inlier_rmse, shift, Rad2Deg(turn), 100 * step.explained,
                    100 * step.contradicted, history_.size(), ok ? "verified" : "refused");
      step.message = buf;
      if (ok) {
        found_ = true;
        best_ = final_pose;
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
