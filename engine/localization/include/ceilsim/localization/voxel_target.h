#pragma once
// The loop's registration target kept up incrementally: one point per map voxel, the weighted
// centroid of every observation that fell into it, moved onto the plane of its neighbourhood
// and given that plane's normal (or none on a crease). Each frame costs O(the voxels it
// touched): centroids are summed in place, two PointGrids follow the moved points, and a
// voxel's plane (neighbours, normal, crease test) is estimated again only when it is new or its
// observations have grown by refresh_growth since; in between, the plane's offset follows the
// current centroids of the same neighbours. No global rebuild. A voxel that already exists takes
// new observations into its centroid and target point only every update_every frames (a new
// voxel at once): the scan then registers against a map whose old parts do not yet hold the last
// few frames, with their pose errors (docs/localization.md "Target update lag").
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "ceilsim/localization/point_grid.h"
#include "ceilsim/localization/registration_target.h"

namespace ceilsim::localization {

struct VoxelTargetOptions {
  int normal_neighbours = 20;  // k of the PCA normals (TargetIndexOptions::normal_neighbours)
  // Each point moves onto its neighbourhood's plane (TargetIndexOptions::project_to_surface).
  bool project_to_surface = true;
  // Above it (after the noise allowance) a voxel sits on a crease: no normal, not projected
  // (TargetIndexOptions::max_surface_variation); 0 = keep every normal.
  double max_surface_variation = 0.1;
  // The crease test's allowance: a voxel's expected noise variance is this times the harmonic
  // mean of its observations' noise_variance (TargetIndex::Build's noise_variances); 0 = none.
  double crease_noise_factor = 1.0;
  // A voxel's plane is estimated again when its observation count has grown by this factor
  // since the last estimate (so O(log n) estimates over n observations); >= 1.
  double refresh_growth = 2.0;
  // Voxels seen before take a frame's observations into their centroid, plane and target point
  // on every update_every-th frame only (their sums take them at once); new voxels enter at
  // once. 1 = every frame. >= 1.
  int update_every = 1;
  double search_cell = 0.09;  // m, cell of the neighbour-search grids
  int threads = 2;            // for the plane estimates (result independent of it)
  // Throws InputError naming the field when a value is out of range.
  void Validate() const;
};

// One frame's points that fell into one map voxel, already averaged (world frame).
struct VoxelObservation {
  uint64_t key = 0;                                 // the map voxel (PackedVoxelKey)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // the frame's centroid in that voxel
  double weight = 0.0;                              // its weight in the voxel's centroid (> 0)
  double count = 0.0;                               // points behind it
  double noise_variance = 0.0;  // their expected positional noise variance, m^2 (0: unknown)
};

// Measured cost of the last Integrate(), milliseconds, and how much it did.
struct VoxelTargetTiming {
  double integrate_ms = 0.0;  // sums and grids
  double planes_ms = 0.0;     // plane estimates
  size_t touched = 0, created = 0, refreshed = 0;
};

class VoxelTarget : public RegistrationTarget {
 public:
  explicit VoxelTarget(const VoxelTargetOptions& options = {});
  ~VoxelTarget() override;
  VoxelTarget(VoxelTarget&&) noexcept;
  VoxelTarget& operator=(VoxelTarget&&) noexcept;

  // Adds one frame's observations (at most one per voxel key, or they are summed in order).
  // Deterministic: voxels are numbered in the order they first appear. With update_every > 1,
  // seen voxels' new observations show in points() on the next frame whose number (calls of
  // Integrate since construction) is a multiple of update_every.
  void Integrate(const std::vector<VoxelObservation>& observations);
  void Clear();

  const std::vector<Eigen::Vector3d>& points() const override { return points_; }
  const std::vector<Eigen::Vector3d>& normals() const override { return normals_; }
  int64_t Nearest(const Eigen::Vector3d& query, double max_distance,
                  double* squared_distance) const override;
  // The voxel centroids before projection, in voxel order.
  const std::vector<Eigen::Vector3d>& centroids() const { return centroids_; }
  const VoxelTargetTiming& timing() const { return timing_; }
  const VoxelTargetOptions& options() const { return options_; }

 private:
  struct Voxel {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // of weight * point
    double weight = 0.0;
    double count = 0.0;
    double inverse_variance = 0.0;  // sum over points of 1 / variance
    double count_at_plane = 0.0;    // count when the plane was last estimated (0: never)
    Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();  // the neighbourhood's mean
    uint64_t stamp = 0;                                     // last frame that touched it
    bool pending = false;  // observed since its last update (update_every > 1)
  };
  void EstimatePlanes(const std::vector<uint32_t>& slots);
  void UpdatePlanePoint(uint32_t slot);  // the stored neighbours' current mean
  Eigen::Vector3d Project(uint32_t slot) const;

  VoxelTargetOptions options_;
  // Voxel key -> slot: a CellHashTable (ceilsim/core/cell_hash_table.h), opaque here.
  struct KeyIndex;
  std::unique_ptr<KeyIndex> slot_of_key_;
  std::vector<Voxel> voxels_;
  std::vector<Eigen::Vector3d> centroids_, points_, normals_;
  // Each voxel's neighbours at its last plane estimate (normal_neighbours slots per voxel,
  // kNoSlot-padded): between estimates the plane's offset follows their current centroids.
  std::vector<uint32_t> neighbours_;
  static constexpr uint32_t kNoSlot = 0xffffffffu;
  std::vector<uint32_t> pending_;  // seen voxels waiting for their update, in order first seen
  PointGrid centroid_grid_, point_grid_;
  uint64_t frame_ = 0;
  VoxelTargetTiming timing_;
};

}  // namespace ceilsim::localization
