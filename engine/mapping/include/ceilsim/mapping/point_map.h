#pragma once
// The robot's point map (docs/mapping.md). map.method: fused keeps a SurfelMap (surfel_map.h)
// behind the same interface; the rest of this comment is map.method: report.
// The report's point map: a sparse grid of cubic cells of side L, created on
// demand. A new point meets the points of its cell (and, with merge_across_borders, of the
// neighbouring cells); all within r of it are replaced, with it, by one point at their
// (count-weighted) average. Afterwards no two points of the map (of a cell, with borders off)
// are within r of each other when remerge is on.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ceilsim/core/cell_hash_table.h"
#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/io.h"
#include "ceilsim/mapping/point_map_options.h"
#include "ceilsim/mapping/surfel_map.h"
#include "ceilsim/mapping/voxel_average.h"

namespace ceilsim {

struct MapPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame, metres
  uint32_t count = 0;                                  // observations merged into it
  // map.method: fused only (report: normal zero, radius, sigma and range 0).
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit surface normal
  double radius = 0.0;                               // metres
  double sigma = 0.0;  // metres: the surfel's position sigma, 1/sqrt(summed weights)
  double range = 0.0;  // metres: range of the nearest measurement merged into it
};

// What InsertFrame did with a frame's points. received = non-finite + near + far. The points
// handed to Insert are the far points plus, for kNone, the near points themselves or, for
// kPreaverage, the pre-averaged points; each ends as inserted_new, merged or invalid.
struct InsertStats {
  size_t received = 0;
  size_t invalid = 0;       // non-finite, or beyond 2^20 voxels (105 km at L = 0.1 m)
  size_t near = 0;          // nearer than the critical distance (body-frame range)
  size_t dropped = 0;       // near points dropped (kDrop)
  size_t preaveraged = 0;   // points the near points became (kPreaverage)
  size_t inserted_new = 0;  // points that met no point within r
  size_t merged = 0;        // points merged into existing ones
  double critical_distance = 0.0;
  // map.method: fused (received = invalid + unusable + merged + conflicting + the rest, which
  // went to new surfels: inserted_new counts the surfels they made).
  size_t unusable = 0;     // no consistent neighbours (depth edges, flying pixels), too oblique
  size_t conflicting = 0;  // agreed in range with a surfel but not in normal: dropped
  size_t violations = 0;   // measurements behind a surfel they saw through
  size_t removed = 0;      // surfels removed (seen through, or never confirmed)
};

enum class InsertOutcome { kNew, kMerged, kInvalid };

struct MapStatistics {
  size_t points = 0;
  size_t cells = 0;   // cells holding at least one point
  size_t voxels = 0;  // search voxels allocated
  size_t bytes = 0;   // as Bytes()
  // map.method: fused: of `bytes`, the per-frame scratch (image-sized buffers and the surfels in
  // view: set by the camera and the view, not by the map's size); surfels held but not (yet)
  // part of the map (unconfirmed, waiting for their timeout).
  size_t scratch_bytes = 0;
  size_t unconfirmed = 0;
  // points_per_cell[k] = number of cells holding exactly k points (k = 0 is always 0: a cell
  // that loses its last point is removed).
  std::vector<size_t> points_per_cell;
};

class PointMap {
 public:
  // Throws InputError when the options are invalid.
  explicit PointMap(PointMapOptions options = {});
  PointMap(const PointMap&) = default;
  PointMap& operator=(const PointMap&) = default;

  // Applies the near filter with the body-frame range and CriticalDistance(K, threshold),
  // transforms to the world and inserts each point in order. Throws InputError for invalid K.
  InsertStats InsertFrame(const std::vector<Eigen::Vector3d>& body_points,
                          const Eigen::Isometry3d& world_from_body, const CameraIntrinsics& K);
  // Inserts one world point standing for `count` observations (count >= 1). map.method: report
  // only (a surfel needs a frame for its normal): asserts for fused.
  InsertOutcome Insert(const Eigen::Vector3d& world_point, uint32_t count = 1);
  void Clear();

  size_t NumPoints() const { return fused() ? surfels_.NumConfirmed() : num_points_; }
  size_t NumCells() const;
  // Memory held: hash tables, voxel records and point storage at their capacity, plus 16 bytes
  // of allocator overhead per heap block.
  size_t Bytes() const;
  MapStatistics Statistics() const;
  // Every point, sorted by cell (i, j, k) and then by when the point was first created.
  std::vector<MapPoint> Points() const;
  // (fused: the confirmed surfels, in SurfelMap::Surfels order.)
  // Points() as a PLY-ready cloud with counts (fused: normals, radius, confidence = frames that
  // merged into the surfel, and sigma, instead of counts).
  PointCloud ToCloud() const;

  const PointMapOptions& options() const { return options_; }
  bool fused() const { return options_.method == MapMethod::kFused; }
  const SurfelMap& surfels() const { return surfels_; }
  // Side of the search voxels: cell_size / ResolvedSubdivision().
  double voxel_size() const { return voxel_; }

 private:
  struct Record {
    double x, y, z;
    uint32_t count;
    uint32_t seq;  // creation order of the oldest point merged into this one
  };
  struct Voxel {
    uint64_t key;
    uint64_t cell_key;
    std::vector<Record> points;
  };
  struct Candidate {  // a point within 2r of the new point
    uint32_t voxel;
    uint32_t slot;
    double d2;  // squared distance to the new point
    bool used;  // merged already
  };
  struct CellDelta {
    uint64_t cell_key;
    int delta;
  };

  bool VoxelOf(const Eigen::Vector3d& p, Eigen::Vector3i* v) const;
  uint64_t CellKeyOfVoxel(const Eigen::Vector3i& v) const;
  void Gather(const Eigen::Vector3d& p, const Eigen::Vector3i& v);
  void MergeRound(Eigen::Vector3d* m, uint64_t* total, uint32_t* seq,
                  const Eigen::Vector3d& center);
  void RemoveUsed(int keep);
  uint32_t VoxelIndex(const Eigen::Vector3i& v);
  void AddCellDelta(uint64_t cell_key, int delta);

  PointMapOptions options_;
  int n_ = 1;         // voxels per cell edge
  double voxel_ = 0;  // L / n
  double inv_voxel_ = 0;
  double r2_ = 0;
  double reach_ = 0;  // 2r plus a margin: the voxel range of a query

  CellHashTable voxel_index_;  // voxel key -> index into voxels_
  std::vector<Voxel> voxels_;
  CellHashTable cells_;  // cell key -> points in the cell
  size_t num_points_ = 0;
  uint32_t next_seq_ = 0;

  // Scratch reused across insertions (no allocation per point).
  std::vector<Candidate> cand_;
  std::vector<CellDelta> deltas_;
  std::vector<uint32_t> nearby_;  // voxels of the last query range
  Eigen::Vector3i nearby_lo_{1, 1, 1}, nearby_hi_{0, 0, 0};
  VoxelAverager near_;

  SurfelMap surfels_;  // map.method: fused
};

}  // namespace ceilsim
