#include "ceilsim/localization/voxel_target.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "ceilsim/core/cell_hash_table.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"
#include "ceilsim/localization/target_index.h"
#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim::localization {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void VoxelTargetOptions::Validate() const {
  if (normal_neighbours < 3 || normal_neighbours > 200)
    throw InputError("voxel_target.normal_neighbours: " + std::to_string(normal_neighbours) +
                     " not in 3..200");
  if (!(max_surface_variation >= 0.0) || !std::isfinite(max_surface_variation))
    throw InputError("voxel_target.max_surface_variation: " +
                     std::to_string(max_surface_variation) + " is not >= 0");
  if (!(crease_noise_factor >= 0.0) || !std::isfinite(crease_noise_factor))
    throw InputError("voxel_target.crease_noise_factor: " + std::to_string(crease_noise_factor) +
                     " is not >= 0");
  if (!(refresh_growth >= 1.0) || !std::isfinite(refresh_growth))
    throw InputError("voxel_target.refresh_growth: " + std::to_string(refresh_growth) +
                     " is not >= 1");
  if (!(search_cell > 0.0) || !std::isfinite(search_cell))
    throw InputError("voxel_target.search_cell: " + std::to_string(search_cell) +
                     " m is not a length > 0");
  if (update_every < 1 || update_every > 1000)
    throw InputError("voxel_target.update_every: " + std::to_string(update_every) +
                     " not in 1..1000");
  if (threads < 1 || threads > 256)
    throw InputError("voxel_target.threads: " + std::to_string(threads) + " not in 1..256");
}

struct VoxelTarget::KeyIndex : CellHashTable {};

VoxelTarget::VoxelTarget(const VoxelTargetOptions& options)
    : options_(options),
      slot_of_key_(std::make_unique<KeyIndex>()),
      centroid_grid_(options.search_cell),
      point_grid_(options.search_cell) {
  options_.Validate();
}
VoxelTarget::~VoxelTarget() = default;
VoxelTarget::VoxelTarget(VoxelTarget&&) noexcept = default;
VoxelTarget& VoxelTarget::operator=(VoxelTarget&&) noexcept = default;

void VoxelTarget::Clear() {
  slot_of_key_->Clear();
  pending_.clear();
  voxels_.clear();
  centroids_.clear();
  points_.clear();
  normals_.clear();
  neighbours_.clear();
  centroid_grid_.Clear();
  point_grid_.Clear();
  timing_ = {};
}

void VoxelTarget::Integrate(const std::vector<VoxelObservation>& observations) {
  const auto t0 = std::chrono::steady_clock::now();
  timing_ = {};
  ++frame_;
  std::vector<uint32_t> touched;
  touched.reserve(observations.size());
  // The voxel table and the voxels are far larger than the caches and a frame's keys hit them
  // at random: the table entry of observation i + 2d and the voxel of observation i + d are
  // asked for ahead (hints only: the loop below does the same work in the same order).
  constexpr size_t kAhead = 8;
  const size_t n = observations.size();
  for (size_t i = 0; i < std::min(n, 2 * kAhead); ++i) slot_of_key_->Prefetch(observations[i].key);
  for (size_t i = 0; i < n; ++i) {
    if (i + 2 * kAhead < n) slot_of_key_->Prefetch(observations[i + 2 * kAhead].key);
    if (i + kAhead < n) {
      const uint32_t ahead = slot_of_key_->Find(observations[i + kAhead].key);
      if (ahead < voxels_.size()) {
        const char* v = reinterpret_cast<const char*>(&voxels_[ahead]);
        __builtin_prefetch(v);
        __builtin_prefetch(v + sizeof(Voxel) - 1);
      }
    }
    const VoxelObservation& o = observations[i];
    if (!(o.weight > 0.0) || !o.point.allFinite()) continue;
    bool fresh = false;
    const uint32_t slot = slot_of_key_->FindOrInsert(o.key, uint32_t(voxels_.size()), &fresh);
    if (fresh) {
      voxels_.emplace_back();
      centroids_.emplace_back();
      points_.emplace_back();
      normals_.emplace_back(Eigen::Vector3d::Zero());
      neighbours_.resize(neighbours_.size() + size_t(options_.normal_neighbours), kNoSlot);
      ++timing_.created;
    }
    Voxel& v = voxels_[slot];
    v.sum += o.weight * o.point;
    v.weight += o.weight;
    v.count += o.count;
    if (o.noise_variance > 0.0) v.inverse_variance += o.count / o.noise_variance;
    if (v.stamp != frame_) {
      v.stamp = frame_;
      if (fresh || options_.update_every <= 1) {
        touched.push_back(slot);
      } else if (!v.pending) {
        v.pending = true;
        pending_.push_back(slot);
      }
    }
  }
  if (options_.update_every > 1 && frame_ % uint64_t(options_.update_every) == 0) {
    for (uint32_t s : pending_) {
      voxels_[s].pending = false;
      touched.push_back(s);
    }
    pending_.clear();
  }
  std::vector<uint32_t> refresh;
  for (uint32_t s : touched) {
    centroids_[s] = voxels_[s].sum / voxels_[s].weight;
    centroid_grid_.Set(s, centroids_[s]);
    const Voxel& v = voxels_[s];
    if (v.count_at_plane == 0.0 || v.count >= options_.refresh_growth * v.count_at_plane)
      refresh.push_back(s);
  }
  timing_.touched = touched.size();
  timing_.refreshed = refresh.size();
  const auto t1 = std::chrono::steady_clock::now();
  EstimatePlanes(refresh);
  timing_.planes_ms = MsSince(t1);
  // Each touched voxel once (the stamps and the pending flags see to it), each writing only its
  // own plane point and target point: split over threads in fixed chunks, the same bytes for any
  // thread count. The grid then takes the points in order.
  parallel::ForEachChunk(touched.size(), 1024, options_.threads, [&](size_t, size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const uint32_t s = touched[i];
      if (voxels_[s].count_at_plane != voxels_[s].count) UpdatePlanePoint(s);  // not estimated now
      points_[s] = Project(s);
    }
  });
  for (uint32_t s : touched) point_grid_.Set(s, points_[s]);
  timing_.integrate_ms = MsSince(t0) - timing_.planes_ms;
}

void VoxelTarget::EstimatePlanes(const std::vector<uint32_t>& slots) {
  const int k = options_.normal_neighbours;
  const double f = options_.crease_noise_factor;
  std::vector<Eigen::Vector3d> normal(slots.size()), mean(slots.size());
  std::vector<uint32_t> found(slots.size() * size_t(k), kNoSlot);
  // Estimated grouped by the search-grid cell they lie in: queries of one cell read the same
  // 27 cells, which then stay in cache. Each estimate is written to its own index, so the
  // order changes no byte.
  std::vector<std::pair<uint64_t, uint32_t>> order(slots.size());
  for (size_t i = 0; i < slots.size(); ++i)
    order[i] = {PackedVoxelKey(centroids_[slots[i]], options_.search_cell), uint32_t(i)};
  std::sort(order.begin(), order.end());
  parallel::ForEachChunk(
      slots.size(), 256, options_.threads, [&](size_t, size_t begin, size_t end) {
        std::vector<uint32_t> nb;
        std::vector<size_t> idx;
        for (size_t at = begin; at < end; ++at) {
          const size_t i = order[at].second;
          centroid_grid_.KNearest(centroids_[slots[i]], k, &nb);
          idx.assign(nb.begin(), nb.end());
          // The crease test's noise: the neighbours' mean expected variance (TargetIndex::Build).
          double noise = 0.0;
          if (f > 0.0) {
            for (uint32_t j : nb) {
              const Voxel& v = voxels_[j];
              if (v.inverse_variance > 0.0) noise += f * v.count / v.inverse_variance;
            }
            noise /= double(std::max<size_t>(nb.size(), 1));
          }
          double variation = 0.0;
          normal[i] = PcaNormal(centroids_, idx, &variation, noise);
          if (options_.max_surface_variation > 0.0 && variation > options_.max_surface_variation)
            normal[i].setZero();  // a crease or a corner: no plane
          mean[i].setZero();
          for (size_t a = 0; a < nb.size(); ++a) found[i * size_t(k) + a] = nb[a];
          for (uint32_t j : nb) mean[i] += centroids_[j];
          mean[i] /= double(std::max<size_t>(nb.size(), 1));
        }
      });
  for (size_t i = 0; i < slots.size(); ++i) {
    Voxel& v = voxels_[slots[i]];
    normals_[slots[i]] = normal[i];
    v.plane_point = mean[i];
    v.count_at_plane = v.count;
    std::copy(found.begin() + long(i) * k, found.begin() + long(i + 1) * k,
              neighbours_.begin() + long(slots[i]) * k);
  }
}

void VoxelTarget::UpdatePlanePoint(uint32_t slot) {
  const size_t k = size_t(options_.normal_neighbours);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  size_t n = 0;
  for (size_t a = 0; a < k; ++a) {
    const uint32_t j = neighbours_[slot * k + a];
    if (j == kNoSlot) break;
    sum += centroids_[j];
    ++n;
  }
  if (n > 0) voxels_[slot].plane_point = sum / double(n);
}

Eigen::Vector3d VoxelTarget::Project(uint32_t slot) const {
  const Eigen::Vector3d& c = centroids_[slot];
  const Eigen::Vector3d& n = normals_[slot];
  if (!options_.project_to_surface || n.isZero()) return c;
  // One moving-least-squares step of degree 1 (Alexa et al. 2003): onto the plane through the
  // neighbourhood's mean along its normal.
  return c - n * n.dot(c - voxels_[slot].plane_point);
}

int64_t VoxelTarget::Nearest(const Eigen::Vector3d& query, double max_distance,
                             double* squared_distance) const {
  return point_grid_.Nearest(query, max_distance, squared_distance);
}

}  // namespace ceilsim::localization
