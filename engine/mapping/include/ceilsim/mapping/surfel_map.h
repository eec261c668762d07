#pragma once
// The fused map (map.method: fused, docs/mapping.md): surfels in the manner of ElasticFusion
// (Whelan et al. 2015, section 3.2 "Surfel fusion" of their RSS paper). Each surfel has a
// position, normal, radius, a sigma (1 / sqrt of the summed weights 1/sigma^2 of the
// measurements merged into it) and a count of the frames that confirmed it.
//
// A frame is fused in these steps (docs/mapping.md, "A frame, step by step"):
//  1. the body points go back to their pixels (they lie on the pixel rays of K) and each pixel
//     gets a normal from the cross product of its neighbours (one-sided at the image border);
//     pixels without consistent neighbours (depth edges, flying pixels) are not used;
//  2. the surfels that can meet a measurement (in the frustum, facing the camera, not behind
//     everything measured around them) are splatted into an index map over the pixels whose
//     rays meet their discs: the nearest per pixel, and of surfels at one depth (within their
//     sigmas) the one whose centre is nearest the ray;
//  3. each pixel's measurement merges into the surfel it sees when their ranges along the ray
//     agree within gate_sigmas sigma and their normals within max_normal_angle, with the weight
//     1/sigma^2 of SensorBelief (depth- and incidence-dependent); the merges of a frame are
//     summed per surfel and applied once. A measurement far behind the surfel it sees has seen
//     through it (a free-space violation): a surfel violated and not merged in the same frame
//     loses a confirmation, an unconfirmed one is removed;
//  4. the pixels that merged nowhere become new surfels, one per grid voxel of side
//     surfel_size; a new surfel none of whose measurements met a surfel within 2 surfel_size
//     along its ray is novel.
// Surfels not confirmed within timeout_frames are removed, except (keep_novel) novel ones never
// seen through whose sigma is at most keep_max_sigma: they are kept as single-view surface.
// Steps 1-3 run on `threads` threads over fixed chunks (image rows, blocks, surfels in view),
// each writing only its own outputs; what depends on order (new surfels, the blocks' counts)
// runs in pixel or chunk order: the same frames give the same bytes whatever the thread count.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ceilsim/core/cell_hash_table.h"
#include "ceilsim/core/intrinsics.h"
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
  bool confirmed = false;  // count >= confirm_frames, or kept
  bool kept = false;       // confirmed as consistent single-view surface (keep_novel)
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
  size_t kept = 0;         // timed out unconfirmed but novel and consistent: kept (keep_novel)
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
  // Of Bytes(): the per-frame scratch (image-sized buffers and the surfels in view), which
  // depends on the camera and the view, not on the map's size.
  size_t ScratchBytes() const;
  // Confirmed surfels (all when `all`), blocks in creation order, each block's surfels in
  // storage order: deterministic for a given sequence of frames.
  std::vector<SurfelValue> Surfels(bool all = false) const;
  uint32_t frames() const { return frame_; }
  // Surfels in view of the last frame that were projected (after the occlusion culling).
  size_t LastVisible() const { return vis_.size(); }
  // Wall time of the stages of the last InsertFrame, ms (docs/mapping.md, "A frame, step by
  // step"): the frame's pixels and depth tiles (1), the surfels in view (3), the splat (4), the
  // measurements (1, 2, 5), the merges summed and applied per surfel in view (5, 6), the
  // new-surfel bins in pixel order (7), the update of the map (new surfels, sweep: 7-8).
  struct StageTimes {
    double prepare = 0, project = 0, splat = 0, measure = 0, merge = 0, gather = 0, update = 0;
  };
  const StageTimes& LastStageTimes() const { return stage_ms_; }
  // Of LastVisible()'s frame: surfels rejected as occluded before their normal was decoded.
  size_t LastEarlyCulled() const { return early_culled_; }
  // For tests: false takes the reference paths (no early rejection of occluded surfels, the
  // splat one pixel at a time) that the fast ones (true, the default) must match bit for bit.
  void SetFastPaths(bool on) { fast_ = on; }

  // Storage of one surfel: 16 bytes (position as 16-bit fixed point in its block, octahedral
  // normal in 2 x 12 bits, bfloat16 sigma, 6-bit radius, frame created, count, range, flags).
  static constexpr size_t kSurfelBytes = 16;
  // Side of the storage blocks (metres): surfels are culled and stored per block.
  static constexpr double kBlockSide = 0.5;

 private:
  struct Packed {
    uint16_t p[3];   // position in the block: origin + (p - 16384) * kStep
    uint16_t sigma;  // bfloat16, metres
    uint16_t first;  // frame created, or frame it lost its confirmation (mod 2^16)
    uint8_t n[3];    // octahedral normal (Cigolle et al. 2014), two 12-bit fields
    uint8_t bits;    // bits 0-5 radius (0.6 .. 1 surfel_size), 6 novel, 7 kept
    uint8_t count;   // frames merged, saturating at 255; 0 = dead
    uint8_t range;   // nearest merged range in 0.05 m steps
  };
  static_assert(sizeof(Packed) == kSurfelBytes);
  struct Block {
    Eigen::Vector3i index;   // block (i, j, k): origin = index * kBlockSide
    uint16_t lo[3], hi[3];   // bounds of its surfels' p (lo > hi: none yet)
    uint32_t tentative = 0;  // surfels not confirmed
    uint32_t dead = 0;       // surfels marked dead, not yet swept
    uint32_t expiry = 0;     // frame at which its oldest tentative surfel times out
    std::vector<Packed> s;
  };
  // A surfel in view of the frame: camera-frame geometry and its splat, and what the frame's
  // measurements did to it.
  struct Visible {
    Eigen::Vector3f pc, nc;  // camera (body) frame position and unit normal
    uint16_t sigma;          // bfloat16, as stored
    uint8_t radius;          // radius code, as stored (radius_[code] in metres)
    uint8_t event;           // what Merge did to it (surfel_map.cpp: kMoved, kConfirmedNow, ...)
    int16_t u0, u1, v0, v1;  // the pixels its splat covers
    uint32_t id;             // block << kSlotBits | slot
  };
  static_assert(sizeof(Visible) == 40);
  struct Slot {  // a pixel: during the splat (depth, d2, vis), then the measurement
    float a;     // splat: depth of the winning surfel; measurement: weight
    uint32_t b;  // splat: squared distance to its centre (float bits); measurement: normal and
                 // range code (see surfel_map.cpp)
    uint32_t c;  // splat: index into vis_; measurement: code and radius code
  };
  static_assert(sizeof(Slot) == 12);
  struct NewSurfel {  // a new surfel's measurements of this frame (offsets from p0)
    Eigen::Vector3f p0 = Eigen::Vector3f::Zero();      // first measurement, relative to origin_
    Eigen::Vector3f sum_wd = Eigen::Vector3f::Zero();  // sum of w (p - p0)
    Eigen::Vector3f sum_wn = Eigen::Vector3f::Zero();  // sum of w n
    float sum_w = 0.0f;
    uint8_t radius = 0xFF;  // smallest radius code of its measurements
    uint8_t range = 0xFF;   // smallest range code
    bool near = false;      // a measurement of it met a surfel near it in range (not novel)
  };

  bool Confirmed(const Packed& s) const;
  // The code (0 .. 63) of a radius (0.6 .. 1 surfel_size): monotonic, so the code of the
  // smallest radius is the smallest code.
  uint8_t RadiusCode(double radius) const;
  // RadiusCode of a measurement's radius, clamped to 0.6 .. 1 surfel_size (float).
  uint8_t MeasuredRadiusCode(float radius) const;
  void Decode(const Block& b, const Packed& s, Eigen::Vector3d* p) const;
  void EncodePosition(const Block& b, const Eigen::Vector3d& p, Packed* s) const;
  void Encode(Block* b, const Eigen::Vector3d& p, Packed* s) const;  // and grows b's bounds
  uint32_t BlockOf(const Eigen::Vector3d& p);                        // creates the block if needed
  void Project(const Eigen::Isometry3d& camera_from_world, const CameraIntrinsics& K);
  void Splat(const CameraIntrinsics& K);
  void Measure(const CameraIntrinsics& K, SurfelFrameStats* st);
  void Merge(const Eigen::Isometry3d& world_from_body, const CameraIntrinsics& K,
             SurfelFrameStats* st);
  void Gather(const Eigen::Isometry3d& world_from_body, const CameraIntrinsics& K,
              SurfelFrameStats* st);
  void Create(SurfelFrameStats* st);
  void Sweep(SurfelFrameStats* st);

  PointMapOptions options_;
  double size_ = 0.0;                     // surfel_size
  double inv_bin_ = 0.0;                  // 1 / surfel_size: the new-surfel grid
  float radius_[64] = {};                 // radius of each radius code, metres
  uint8_t code_max_ = 63, code_min_ = 0;  // MeasuredRadiusCode of surfel_size, 0.6 of it
  int threads_ = 1;
  bool fast_ = true;
  StageTimes stage_ms_;
  size_t early_culled_ = 0;
  std::vector<Block> blocks_;
  CellHashTable block_index_;  // block key -> index into blocks_
  size_t num_surfels_ = 0, num_confirmed_ = 0;
  uint32_t frame_ = 0;

  // Scratch reused across frames.
  std::vector<Eigen::Vector3f> pts_;  // the frame's point per pixel (body frame)
  std::vector<float> rng_;            // its range, 0 = none
  std::vector<float> tile_max_;       // largest depth measured in each 8 x 8 tile, dilated
  std::vector<float> tile_raw_;       // the same before dilation
  std::vector<float> coarse_max_;     // ... in each 32 x 32 tile
  std::vector<Slot> slots_;           // per pixel
  std::vector<Visible> vis_;          // surfels in view
  std::vector<std::vector<Visible>> chunk_vis_;  // per block chunk, concatenated into vis_
  // vis_ entries by band of rows (the splat), then the pixels of each vis_ entry (Merge).
  std::vector<uint32_t> band_start_, band_items_, band_fill_;
  std::vector<NewSurfel> fresh_;
  CellHashTable fresh_index_;                               // grid voxel -> index into fresh_
  Eigen::Vector3d fresh_origin_ = Eigen::Vector3d::Zero();  // the frame's camera position
};

}  // namespace ceilsim
