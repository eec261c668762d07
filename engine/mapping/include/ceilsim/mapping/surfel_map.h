#pragma once
// The fused map (map.method: fused, docs/mapping.md): surfels in the manner of ElasticFusion
// (Whelan et al. 2015, section 3.2 "Surfel fusion" of their RSS paper). Each surfel has a
// position, normal, radius, a sigma (1 / sqrt of the summed weights 1/sigma^2 of the
// measurements merged into it) and a count of the frames that confirmed it.
//
// A frame is fused in four steps:
//  1. the body points go back to their pixels (they lie on the pixel rays of K) and each pixel
//     gets a normal from the cross product of its neighbours; pixels without four consistent
//     neighbours (depth edges, flying pixels) are not used;
//  2. the surfels near the camera are splatted into an index map: the nearest per pixel, and of
//     surfels at one depth (within their sigmas) the one whose centre is nearest the pixel;
//  3. each pixel's measurement merges into the surfel it sees when their ranges along the ray
//     agree within gate_sigmas sigma and their normals within max_normal_angle, with the weight
//     1/sigma^2 of SensorBelief (depth- and incidence-dependent). A measurement far behind the
//     surfel it sees has seen through it (a free-space violation): a surfel violated and not
//     confirmed in the same frame loses a confirmation, an unconfirmed one is removed;
//  4. the pixels that merged nowhere become new surfels, one per grid voxel of side
//     surfel_size.
// Surfels not confirmed within timeout_frames are removed. Everything is sequential in pixel
// order: the result does not depend on a thread count.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/mapping/cell_hash_table.h"
#include "ceilsim/mapping/point_map_options.h"

namespace ceilsim {

// One surfel as the map stores it, decoded.
struct SurfelValue {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, towards the sensor that saw it
  double radius = 0.0;                                 // metres
  double sigma = 0.0;                                  // metres: 1/sqrt(sum of the merged weights)
  uint32_t count = 0;      // frames that merged into it (saturates at 255)
  double range = 0.0;      // metres: range of the nearest measurement merged (0.05 m steps)
  bool confirmed = false;  // count >= confirm_frames
};

// What one fused frame did (a subset of PointMap's InsertStats, filled by InsertFrame).
struct SurfelFrameStats {
  size_t received = 0;
  size_t invalid = 0;      // non-finite, behind the camera or outside the image
  size_t unusable = 0;     // no consistent neighbours (edges, flying pixels) or too oblique
  size_t merged = 0;       // measurements merged into a surfel
  size_t conflicting = 0;  // near a surfel in range but not in normal: dropped
  size_t violations = 0;   // measurements behind a surfel they saw through
  size_t created = 0;      // new surfels
  size_t removed = 0;      // surfels removed (violated or timed out)
};

class SurfelMap {
 public:
  // `options` must be valid (PointMapOptions::Validate); asserts otherwise.
  explicit SurfelMap(const PointMapOptions& options = {});

  // Fuses one frame: body points (x forward, y left, z up) on the pixel rays of K, the pose of
  // the body in the world. Non-finite points insert nothing.
  SurfelFrameStats InsertFrame(const std::vector<Eigen::Vector3d>& body_points,
                               const Eigen::Isometry3d& world_from_body, const CameraIntrinsics& K);
  void Clear();

  size_t NumSurfels() const { return num_surfels_; }      // confirmed and not
  size_t NumConfirmed() const { return num_confirmed_; }  // what Points() returns
  size_t NumBlocks() const { return blocks_.size(); }
  // Memory held: blocks at their capacity, the block hash, the per-frame scratch, plus 16 bytes
  // of allocator overhead per heap block.
  size_t Bytes() const;
  // Confirmed surfels (all when `all`), blocks in creation order, each block's surfels in
  // storage order: deterministic for a given sequence of frames.
  std::vector<SurfelValue> Surfels(bool all = false) const;
  uint32_t frames() const { return frame_; }

  // Storage of one surfel: 22 bytes (position as 16-bit fixed point in its block, octahedral
  // normal, bfloat16 radius and sigma).
  static constexpr size_t kSurfelBytes = 22;
  // Side of the storage blocks (metres): surfels are culled and stored per block.
  static constexpr double kBlockSide = 0.5;

 private:
  struct Packed {
    uint16_t p[3];           // position in the block: origin + (p - 16384) * kStep
    int16_t n[2];            // octahedral normal (Cigolle et al. 2014)
    uint16_t radius, sigma;  // bfloat16
    uint16_t first, last;    // frame created, frame last merged (mod 2^16)
    uint8_t count;           // frames merged
    uint8_t flags;           // per-frame state (kMerged, kViolated, kTouched, kDead)
    uint8_t range;           // nearest merged range in 0.05 m steps
    uint8_t pad;
  };
  static_assert(sizeof(Packed) == kSurfelBytes);
  struct Block {
    Eigen::Vector3i index;  // block (i, j, k): origin = index * kBlockSide
    uint32_t tentative = 0;
    uint32_t dead = 0;
    std::vector<Packed> s;
  };
  struct NewSurfel {  // a new surfel's measurements of this frame (offsets from p0)
    Eigen::Vector3f p0 = Eigen::Vector3f::Zero();      // first measurement, relative to origin_
    Eigen::Vector3f sum_wd = Eigen::Vector3f::Zero();  // sum of w (p - p0)
    Eigen::Vector3f sum_wn = Eigen::Vector3f::Zero();  // sum of w n
    float sum_w = 0.0f;
    float radius = 0.0f;
    float range = 0.0f;
  };

  void Decode(const Block& b, const Packed& s, Eigen::Vector3d* p) const;
  void Encode(const Block& b, const Eigen::Vector3d& p, Packed* s) const;
  uint32_t BlockOf(const Eigen::Vector3d& p);  // creates the block if needed
  void Merge(uint32_t id, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double w,
             double radius, double range);
  void Touch(uint32_t id, uint8_t flag);
  void Splat(const Eigen::Isometry3d& camera_from_world, const CameraIntrinsics& K);
  void EndFrame(SurfelFrameStats* st);
  void Sweep(SurfelFrameStats* st);

  PointMapOptions options_;
  double size_ = 0.0;     // surfel_size
  double inv_bin_ = 0.0;  // 1 / surfel_size: the new-surfel grid
  std::vector<Block> blocks_;
  CellHashTable block_index_;  // block key -> index into blocks_
  size_t num_surfels_ = 0, num_confirmed_ = 0;
  uint32_t frame_ = 0;

  // Scratch reused across frames.
  std::vector<float> range_;           // the frame's range image, 0 = none
  std::vector<float> zbuf_;            // depth of the surfel splatted in each pixel
  std::vector<float> dist_;            // its centre's squared distance to the pixel, pixels^2
  std::vector<float> zsig_;            // its sigma
  std::vector<Eigen::Vector3f> rays_;  // unit ray of each pixel, for rays_k_
  CameraIntrinsics rays_k_;
  std::vector<uint32_t> index_;  // surfel id (block << 15 | slot) per pixel
  std::vector<uint32_t> touched_;
  std::vector<NewSurfel> fresh_;
  CellHashTable fresh_index_;                               // grid voxel -> index into fresh_
  Eigen::Vector3d fresh_origin_ = Eigen::Vector3d::Zero();  // the frame's camera position
};

}  // namespace ceilsim
