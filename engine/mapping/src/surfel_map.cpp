#include "ceilsim/mapping/surfel_map.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "ceilsim/core/parallel_chunks.h"

namespace ceilsim {

namespace {

using parallel::ForEachChunk;

constexpr double kStep = SurfelMap::kBlockSide / 32768.0;  // position quantum, 15 um
constexpr uint32_t kSlotBits = 15;
constexpr uint32_t kMaxSlots = 1u << kSlotBits;
constexpr size_t kHeapBlockOverhead = 16;
constexpr uint32_t kNever = std::numeric_limits<uint32_t>::max();
constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

// Packed::bits.
constexpr uint8_t kRadiusMask = 0x3F;
constexpr uint8_t kNovel = 0x40;  // made from measurements that met no surfel near them
constexpr uint8_t kKept = 0x80;   // timed out novel and consistent: confirmed single-view

// What Merge did to a surfel in view, for its block's counts (SurfelMap::Visible::event).
constexpr uint8_t kMoved = 1;           // merged into: its position moved
constexpr uint8_t kConfirmedNow = 2;    // merged into and confirmed by it
constexpr uint8_t kUnconfirmedNow = 4;  // seen through: lost its confirmation
constexpr uint8_t kDiedNow = 8;         // seen through: removed

// A pixel's code after the measurement pass (Slot::c): the type in bits 30-31, flags, its
// radius code in bits 22-27 and the index into vis_ of the surfel it met in bits 0-21; Slot::b
// holds its normal in 2 x 12 bits (bits 0-23) and its range code (bits 24-31).
constexpr uint32_t kTypeShift = 30;
constexpr uint32_t kSkip = 0, kMergeType = 1, kNewType = 2;
constexpr uint32_t kViolatedBit = 1u << 29;  // it saw through vis (a new surfel behind it)
constexpr uint32_t kNearBit = 1u << 28;      // it met a surfel within 2 surfel_size in range
constexpr uint32_t kRadiusShift = 22;
constexpr uint32_t kVisMask = (1u << 22) - 1;
constexpr uint32_t kNoVis = kVisMask;     // during the splat: no surfel in the pixel
constexpr size_t kMaxVisible = kVisMask;  // surfels in view beyond this are not projected

constexpr int kTile = 8;     // pixels: tiles of the measured depth's maximum
constexpr int kCoarse = 32;  // pixels: coarse tiles, for blocks covering many tiles
constexpr int kBandRows = 8;
constexpr float kMaxSplat = 8.0f;  // pixels: a surfel nearer than r f / 8 covers a few only

// Four floats (and their comparison masks) as one SSE2 register.
using V4f = float __attribute__((vector_size(16)));
using V4i = int32_t __attribute__((vector_size(16)));
constexpr V4f kLanes = {0.0f, 1.0f, 2.0f, 3.0f};
constexpr V4i kLaneIndex = {0, 1, 2, 3};

// The square roots of four floats, each correctly rounded (IEEE 754), as std::sqrt's.
inline V4f Sqrt4(V4f x) {
#if defined(__SSE2__)
  return V4f(_mm_sqrt_ps(__m128(x)));
#else
  return V4f{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// std::lround (halves away from zero) without the libm call, for |x| < 2^62: x minus its
// truncation is exact (Sterbenz), so the comparison with 1/2 decides as lround does.
inline long RoundHalfAway(double x) {
  const long i = long(x);
  const double frac = x - double(i);
  return i + long(frac >= 0.5) - long(frac <= -0.5);
}
inline long RoundHalfAway(float x) {
  const long i = long(x);
  const float frac = x - float(i);
  return i + long(frac >= 0.5f) - long(frac <= -0.5f);
}

inline int FastFloor(double x) {
  const int i = int(x);
  return i - int(x < double(i));
}

// bfloat16: the upper half of an IEEE single, rounded to nearest even.
inline uint16_t ToBf16(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  u += 0x7FFFu + ((u >> 16) & 1u);
  return uint16_t(u >> 16);
}
inline float FromBf16(uint16_t h) {
  const uint32_t u = uint32_t(h) << 16;
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}

// Octahedral normal encoding (Cigolle et al. 2014, "A survey of efficient representations for
// independent unit vectors", section 3.4), as two fields of `levels` steps (-1 .. 1, with 0
// exact).
inline void Octahedral(const Eigen::Vector3d& n, double* x, double* y) {
  const double l1 = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
  *x = n.x() / l1;
  *y = n.y() / l1;
  if (n.z() < 0) {
    const double ox = *x, oy = *y;
    *x = (1.0 - std::abs(oy)) * (ox >= 0 ? 1.0 : -1.0);
    *y = (1.0 - std::abs(ox)) * (oy >= 0 ? 1.0 : -1.0);
  }
}
inline Eigen::Vector3f FromOctahedral(float x, float y) {
  const float z = 1.0f - std::abs(x) - std::abs(y);
  if (z < 0) {
    const float ox = x, oy = y;
    x = (1.0f - std::abs(oy)) * (ox >= 0 ? 1.0f : -1.0f);
    y = (1.0f - std::abs(ox)) * (oy >= 0 ? 1.0f : -1.0f);
  }
  return Eigen::Vector3f(x, y, z);
}
constexpr double kOct12 = 2047.0;  // 12-bit fields: 0 .. 4094
inline void EncodeNormal12(const Eigen::Vector3d& n, uint8_t out[3]) {
  double x, y;
  Octahedral(n, &x, &y);
  const uint32_t ix = uint32_t(RoundHalfAway(std::clamp(x, -1.0, 1.0) * kOct12 + kOct12));
  const uint32_t iy = uint32_t(RoundHalfAway(std::clamp(y, -1.0, 1.0) * kOct12 + kOct12));
  out[0] = uint8_t(ix & 0xFF);
  out[1] = uint8_t((ix >> 8) | ((iy & 0xF) << 4));
  out[2] = uint8_t(iy >> 4);
}
// The octahedral coordinate of each 12-bit field value, float((v - 2047) / 2047.0).
struct Oct12Table {
  float value[4096];
  Oct12Table() {
    for (int v = 0; v < 4096; ++v) value[v] = float((double(v) - kOct12) / kOct12);
  }
};
const Oct12Table kOct12Table;
inline Eigen::Vector3f DecodeNormal12Unnormalized(const uint8_t in[3]) {
  const uint32_t ix = uint32_t(in[0]) | (uint32_t(in[1] & 0xF) << 8);
  const uint32_t iy = uint32_t(in[1] >> 4) | (uint32_t(in[2]) << 4);
  return FromOctahedral(kOct12Table.value[ix], kOct12Table.value[iy]);
}
inline Eigen::Vector3f DecodeNormal12(const uint8_t in[3]) {
  return DecodeNormal12Unnormalized(in).normalized();
}
// A pixel's normal in 24 bits (two 12-bit octahedral fields, as EncodeNormal12), unnormalized
// when decoded.
inline uint32_t EncodeNormal24(const Eigen::Vector3f& n) {
  const float l1 = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
  float x = n.x() / l1, y = n.y() / l1;
  if (n.z() < 0) {
    const float ox = x, oy = y;
    x = (1.0f - std::abs(oy)) * (ox >= 0 ? 1.0f : -1.0f);
    y = (1.0f - std::abs(ox)) * (oy >= 0 ? 1.0f : -1.0f);
  }
  const float k = float(kOct12);
  const uint32_t ix = uint32_t(RoundHalfAway(std::clamp(x, -1.0f, 1.0f) * k + k));
  const uint32_t iy = uint32_t(RoundHalfAway(std::clamp(y, -1.0f, 1.0f) * k + k));
  return ix | (iy << 12);
}
inline Eigen::Vector3f DecodeNormal24(uint32_t c) {
  return FromOctahedral(kOct12Table.value[c & 0xFFF], kOct12Table.value[(c >> 12) & 0xFFF]);
}

// A range in 0.05 m steps (0 .. 255).
inline uint8_t RangeCode(float range) {
  return uint8_t(std::min(255L, RoundHalfAway(std::min(range * 20.0f, 1e6f))));
}

}  // namespace

SurfelMap::SurfelMap(const PointMapOptions& options) : options_(options) {
  assert(options.fused.surfel_size > 0);
  size_ = options_.fused.surfel_size;
  inv_bin_ = 1.0 / size_;
  threads_ = parallel::ResolveThreads(options_.fused.threads);
  for (int c = 0; c < 64; ++c) radius_[c] = float(size_ * (0.6 + 0.4 * double(c) / 63.0));
  code_max_ = RadiusCode(double(float(size_)));
  code_min_ = RadiusCode(double(float(0.6 * size_)));
}

uint8_t SurfelMap::RadiusCode(double radius) const {
  const long code = RoundHalfAway(std::clamp((radius / size_ - 0.6) / 0.4 * 63.0, -1e6, 1e6));
  return uint8_t(std::clamp(code, 0L, 63L));
}

uint8_t SurfelMap::MeasuredRadiusCode(float radius) const {
  if (radius >= float(size_)) return code_max_;  // clamped (most pixels beyond ~1.3 m)
  if (radius <= float(0.6 * size_)) return code_min_;
  return RadiusCode(double(radius));
}

void SurfelMap::Clear() {
  blocks_.clear();
  block_index_.Clear();
  num_surfels_ = num_confirmed_ = 0;
  frame_ = 0;
  vis_.clear();
  fresh_.clear();
  fresh_index_.Clear();
}

bool SurfelMap::Confirmed(const Packed& s) const {
  return s.count >= uint32_t(options_.fused.confirm_frames) || (s.bits & kKept);
}

void SurfelMap::Decode(const Block& b, const Packed& s, Eigen::Vector3d* p) const {
  const Eigen::Vector3d origin = b.index.cast<double>() * kBlockSide;
  *p = origin + kStep * Eigen::Vector3d(double(s.p[0]) - 16384.0, double(s.p[1]) - 16384.0,
                                        double(s.p[2]) - 16384.0);
}

void SurfelMap::EncodePosition(const Block& b, const Eigen::Vector3d& p, Packed* s) const {
  const Eigen::Vector3d q = (p - b.index.cast<double>() * kBlockSide) / kStep;
  for (int a = 0; a < 3; ++a)  // a surfel may drift a quarter block out of its block
    s->p[a] = uint16_t(std::clamp(RoundHalfAway(std::clamp(q[a], -1e6, 1e6)) + 16384L, 0L, 65535L));
}

void SurfelMap::Encode(Block* b, const Eigen::Vector3d& p, Packed* s) const {
  EncodePosition(*b, p, s);
  for (int a = 0; a < 3; ++a) {
    b->lo[a] = std::min(b->lo[a], s->p[a]);
    b->hi[a] = std::max(b->hi[a], s->p[a]);
  }
}

uint32_t SurfelMap::BlockOf(const Eigen::Vector3d& p) {
  const Eigen::Vector3i bi(FastFloor(p.x() / kBlockSide), FastFloor(p.y() / kBlockSide),
                           FastFloor(p.z() / kBlockSide));
  bool inserted = false;
  const uint32_t index =
      block_index_.FindOrInsert(PackCellKey(bi), uint32_t(blocks_.size()), &inserted);
  if (inserted) {
    blocks_.emplace_back();
    Block& b = blocks_.back();
    b.index = bi;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = 65535;
      b.hi[a] = 0;
    }
    b.expiry = kNever;
  }
  return index;
}

// The surfels that can meet a measurement of this frame, with their camera-frame geometry and
// splat: blocks and surfels in the view frustum, facing the camera, and not behind everything
// measured around them by more than any gate could bridge (the occluded ones, most of those in
// the frustum of an apartment's view).
void SurfelMap::Project(const Eigen::Isometry3d& camera_from_world, const CameraIntrinsics& K) {
  const FusedMapOptions& fo = options_.fused;
  const SensorBelief& sb = fo.sensor;
  const int W = K.width, H = K.height;
  const float f = float(K.Focal()), cx = float(W / 2.0), cy = float(H / 2.0);
  const Eigen::Matrix3f R = camera_from_world.linear().cast<float>();
  const int tw = (W + kTile - 1) / kTile, th = (H + kTile - 1) / kTile;
  const int cw = (W + kCoarse - 1) / kCoarse;
  const double k_gate = fo.gate_sigmas;
  const double dphi = sb.lateral_px / double(f);
  const double tan_max = std::tan(fo.max_incidence);
  // How far behind the deepest measurement around it a surfel can still be met by one: the
  // gate (the range sigma at that depth, with the lateral term at the incidence `tan_i`, and
  // the surfel's own sigma over the smallest cosine the association allows, 0.25), plus the
  // range its plane spans over the 1.5 radii a measurement may lie from its centre, plus 2 cm.
  auto margin = [&](double d, double sigma_s, double tan_i, double radius) {
    const double sd = sb.axial_a + sb.axial_b * (d - sb.axial_c) * (d - sb.axial_c) +
                      sb.quant_coefficient * d * d + sb.min_sigma + 1.2 * d * dphi * tan_i;
    return 1.5 * radius * std::min(tan_i, 4.0) + k_gate * (sd + 4.0 * sigma_s) + 0.02;
  };
  const size_t chunk = 32;
  const size_t chunks = parallel::ChunkCount(blocks_.size(), chunk);
  if (chunk_vis_.size() < chunks) chunk_vis_.resize(chunks);
  std::vector<size_t> culled(chunks, 0);
  ForEachChunk(blocks_.size(), chunk, threads_, [&](size_t c, size_t begin, size_t end) {
    std::vector<Visible>& out = chunk_vis_[c];
    out.clear();
    for (size_t bi = begin; bi < end; ++bi) {
      const Block& b = blocks_[bi];
      if (b.s.empty() || b.lo[0] > b.hi[0]) continue;
      const Eigen::Vector3d origin = b.index.cast<double>() * kBlockSide;
      // The block's surfels' bounds, grown by a surfel radius.
      Eigen::Vector3d lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[a] = origin[a] + kStep * (double(b.lo[a]) - 16384.0) - size_;
        hi[a] = origin[a] + kStep * (double(b.hi[a]) - 16384.0) + size_;
      }
      double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
      double umin = xmin, umax = -xmin, vmin = xmin, vmax = -xmin;
      bool behind = false;
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d w(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(),
                                corner & 4 ? hi.z() : lo.z());
        const Eigen::Vector3d p = camera_from_world * w;
        xmin = std::min(xmin, p.x());
        xmax = std::max(xmax, p.x());
        if (p.x() < 0.05) {
          behind = true;
          continue;
        }
        const double u = cx - f * p.y() / p.x() - 0.5, v = cy - f * p.z() / p.x() - 0.5;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
      if (xmax < 0.05) continue;
      int u0 = 0, u1 = W - 1, v0 = 0, v1 = H - 1;
      if (!behind) {  // all corners in front: the box projects inside their hull
        if (umax < -kMaxSplat || umin > W - 1 + kMaxSplat || vmax < -kMaxSplat ||
            vmin > H - 1 + kMaxSplat)
          continue;
        u0 = std::clamp(int(std::floor(umin)) - 1, 0, W - 1);
        u1 = std::clamp(int(std::ceil(umax)) + 1, 0, W - 1);
        v0 = std::clamp(int(std::floor(vmin)) - 1, 0, H - 1);
        v1 = std::clamp(int(std::ceil(vmax)) + 1, 0, H - 1);
      }
      // The deepest measurement over the block's image rectangle.
      float deepest = -1.0f;
      if ((u1 / kTile - u0 / kTile + 1) * (v1 / kTile - v0 / kTile + 1) > 64) {
        for (int ty = v0 / kCoarse; ty <= v1 / kCoarse; ++ty)
          for (int tx = u0 / kCoarse; tx <= u1 / kCoarse; ++tx)
            deepest = std::max(deepest, coarse_max_[size_t(ty) * size_t(cw) + size_t(tx)]);
      } else {
        for (int ty = v0 / kTile; ty <= v1 / kTile; ++ty)
          for (int tx = u0 / kTile; tx <= u1 / kTile; ++tx)
            deepest = std::max(deepest, tile_raw_[size_t(ty) * size_t(tw) + size_t(tx)]);
      }
      if (deepest < 0.0f) continue;  // nothing measured there
      if (xmin > deepest + margin(deepest, size_, tan_max, size_)) continue;
      // Block-relative arithmetic in float keeps the precision of the 15 um grid.
      const Eigen::Vector3f o = (camera_from_world * origin).cast<float>();
      const float step = float(kStep);
      for (uint32_t slot = 0; slot < b.s.size(); ++slot) {
        const Packed& s = b.s[slot];
        if (s.count == 0) continue;
        const Eigen::Vector3f local(step * (float(s.p[0]) - 16384.0f),
                                    step * (float(s.p[1]) - 16384.0f),
                                    step * (float(s.p[2]) - 16384.0f));
        const Eigen::Vector3f pc = o + R * local;
        if (pc.x() < 0.05f) continue;
        const float inv = 1.0f / pc.x();
        const float uf = cx - f * pc.y() * inv - 0.5f, vf = cy - f * pc.z() * inv - 0.5f;
        const float radius = radius_[s.bits & kRadiusMask];
        const float rp = std::min(kMaxSplat, radius * f * inv);
        int su0 = int(std::ceil(uf - rp)), su1 = int(std::floor(uf + rp));
        int sv0 = int(std::ceil(vf - rp)), sv1 = int(std::floor(vf + rp));
        if (su0 > su1) su0 = su1 = int(RoundHalfAway(uf));
        if (sv0 > sv1) sv0 = sv1 = int(RoundHalfAway(vf));
        const float sigma = FromBf16(s.sigma);
        const int tx = std::clamp(int(RoundHalfAway(uf)), 0, W - 1) / kTile;
        const int ty = std::clamp(int(RoundHalfAway(vf)), 0, H - 1) / kTile;
        const float around = tile_max_[size_t(ty) * size_t(tw) + size_t(tx)];
        if (around < 0.0f) continue;
        // Behind by more than the margin at the largest incidence (the largest margin, plus
        // 1 um for rounding): culled whatever its normal, which is not decoded.
        if (fast_ && pc.x() > around &&
            pc.x() > around + margin(around, sigma, tan_max, radius) + 1e-6) {
          ++culled[c];
          continue;
        }
        const Eigen::Vector3f nc = R * DecodeNormal12(s.n);
        const float facing = -nc.dot(pc) / pc.norm();  // cosine of the view angle
        if (facing <= 0.0f) continue;                  // seen from behind
        if (pc.x() > around) {  // behind everything measured around it: can it still be met?
          const double cv = std::max(double(facing), 1.0 / std::sqrt(1.0 + tan_max * tan_max));
          const double tan_i = std::sqrt(1.0 - cv * cv) / cv;
          if (pc.x() > around + margin(around, sigma, tan_i, radius)) continue;
        }
        // The disc lies in the box pc +- radius sqrt(1 - n_a^2) along each axis a; in front of
        // the camera the box projects inside its corners' projections (a thin ellipse for a
        // surfel seen obliquely, e.g. the floor).
        const Eigen::Vector3f ext =
            radius * (Eigen::Vector3f::Ones() - nc.cwiseProduct(nc)).cwiseMax(0.0f).cwiseSqrt();
        if (pc.x() - ext.x() > 0.05f) {
          const float x0 = 1.0f / (pc.x() - ext.x()), x1 = 1.0f / (pc.x() + ext.x());
          const float ya = pc.y() - ext.y(), yb = pc.y() + ext.y();
          const float za = pc.z() - ext.z(), zb = pc.z() + ext.z();
          const float ylo = std::min(ya * x0, ya * x1), yhi = std::max(yb * x0, yb * x1);
          const float zlo = std::min(za * x0, za * x1), zhi = std::max(zb * x0, zb * x1);
          su0 = std::max(su0, int(std::floor(cx - f * yhi - 0.5f)));
          su1 = std::min(su1, int(std::ceil(cx - f * ylo - 0.5f)));
          sv0 = std::max(sv0, int(std::floor(cy - f * zhi - 0.5f)));
          sv1 = std::min(sv1, int(std::ceil(cy - f * zlo - 0.5f)));
        }
        su0 = std::max(su0, 0);
        sv0 = std::max(sv0, 0);
        su1 = std::min(su1, W - 1);
        sv1 = std::min(sv1, H - 1);
        if (su0 > su1 || sv0 > sv1) continue;
        Visible v;
        v.pc = pc;
        v.nc = nc;
        v.radius = uint8_t(s.bits & kRadiusMask);
        v.sigma = s.sigma;
        v.u0 = int16_t(su0);
        v.u1 = int16_t(su1);
        v.v0 = int16_t(sv0);
        v.v1 = int16_t(sv1);
        v.id = (uint32_t(bi) << kSlotBits) | slot;
        v.event = 0;
        out.push_back(v);
      }
    }
  });
  (void)th;
  size_t total = 0;
  early_culled_ = 0;
  for (size_t c = 0; c < chunks; ++c) {
    total += chunk_vis_[c].size();
    early_culled_ += culled[c];
  }
  total = std::min(total, kMaxVisible);
  vis_.clear();
  // Sized to what is in view: exactly when it grows, at most an eighth more when it shrinks.
  if (vis_.capacity() > total + total / 8 + 256) std::vector<Visible>().swap(vis_);
  vis_.reserve(total);
  for (size_t c = 0; c < chunks; ++c) {
    const std::vector<Visible>& part = chunk_vis_[c];
    const size_t room = kMaxVisible - vis_.size();
    vis_.insert(vis_.end(), part.begin(), part.begin() + std::min(part.size(), room));
  }
  // The parts are copied: their memory goes back (vis_ alone is held between frames).
  for (std::vector<Visible>& part : chunk_vis_) std::vector<Visible>().swap(part);
}

// The index map: each visible surfel over the pixels within its projected radius; the nearest
// surfel wins a pixel, and of surfels at one depth (within 2 sigma of each other) the one whose
// centre is nearest the pixel, so that neighbours on a surface share pixels and none starves.
// Bands of rows run in parallel; each sees its surfels in vis_ order, so the result does not
// depend on the thread count.
void SurfelMap::Splat(const CameraIntrinsics& K) {
  const int W = K.width, H = K.height;
  const float f = float(K.Focal()), cx = float(W / 2.0), cy = float(H / 2.0);
  const int bands = (H + kBandRows - 1) / kBandRows;
  band_start_.assign(size_t(bands) + 1, 0);
  for (const Visible& v : vis_)
    for (int b = v.v0 / kBandRows; b <= v.v1 / kBandRows; ++b) ++band_start_[size_t(b) + 1];
  for (int b = 0; b < bands; ++b) band_start_[size_t(b) + 1] += band_start_[size_t(b)];
  band_items_.resize(band_start_.back());
  {
    std::vector<uint32_t>& fill = band_fill_;
    fill.assign(band_start_.begin(), band_start_.end() - 1);
    for (uint32_t i = 0; i < vis_.size(); ++i)
      for (int b = vis_[i].v0 / kBandRows; b <= vis_[i].v1 / kBandRows; ++b)
        band_items_[fill[size_t(b)]++] = i;
  }
  const float inf = std::numeric_limits<float>::infinity();
  ForEachChunk(size_t(bands), 1, threads_, [&](size_t band, size_t, size_t) {
    const int r0 = int(band) * kBandRows, r1 = std::min(H, r0 + kBandRows) - 1;
    // The band's pixels during the splat (a few tens of kB, in cache); only the winner goes
    // to slots_.
    // Per pixel (one array each, so that four pixels load and store as one register): the
    // depth of its winner, the squared distance to the winner's centre, its index into vis_ and
    // its sigma; 3 pixels of padding past the band.
    const size_t band_pixels = size_t(r1 - r0 + 1) * size_t(W);
    std::vector<float> band_f(3 * (band_pixels + 3), 0.0f);
    std::vector<uint32_t> band_vis(band_pixels + 3, kNoVis);
    float* const px_depth = band_f.data();
    float* const px_d2 = px_depth + band_pixels + 3;
    float* const px_sigma = px_d2 + band_pixels + 3;
    std::fill(px_depth, px_depth + band_pixels + 3, inf);
    for (uint32_t it = band_start_[band]; it < band_start_[band + 1]; ++it) {
      const uint32_t i = band_items_[it];
      const Visible& s = vis_[i];
      // The pixels whose rays meet the surfel's disc (an ellipse in the image, thin for a
      // surfel seen obliquely): the depth and the lateral distance where they meet it.
      const float radius = radius_[s.radius], sigma = FromBf16(s.sigma);
      const float np = s.nc.dot(s.pc), r2 = radius * radius;
      // Four pixels of a row at a time (GCC/Clang vector extensions, SSE2): each lane does
      // the scalar test's float operations in its order (Eigen's dot of 3 is
      // a0 b0 + (a1 b1 + a2 b2)), so the result is the same bit for bit.
      const float nx = s.nc.x(), ny = s.nc.y(), nz = s.nc.z();
      const float pcx = s.pc.x(), pcy = s.pc.y(), pcz = s.pc.z();
      const float nxf = nx * f, edge = -0.02f * f;  // within ~1 deg of edge-on: skipped
      if (!fast_) {                                 // the reference: one pixel at a time
        for (int v = std::max(int(s.v0), r0); v <= std::min(int(s.v1), r1); ++v)
          for (int u = s.u0; u <= s.u1; ++u) {
            const Eigen::Vector3f d(f, cx - (float(u) + 0.5f), cy - (float(v) + 0.5f));
            const float nd = s.nc.dot(d);
            if (!(nd < edge)) continue;
            const Eigen::Vector3f q = (np / nd) * d;
            const float d2 = (q - s.pc).squaredNorm();
            if (d2 > r2) continue;
            const float depth = q.x();
            const size_t j = size_t(v - r0) * size_t(W) + size_t(u);
            if (band_vis[j] != kNoVis) {
              const float tol =
                  2.0f * std::sqrt(sigma * sigma + px_sigma[j] * px_sigma[j]) + 0.001f;
              if (depth > px_depth[j] + tol) continue;
              if (depth >= px_depth[j] - tol && d2 >= px_d2[j]) continue;
            }
            px_depth[j] = depth;
            px_d2[j] = d2;
            band_vis[j] = i;
            px_sigma[j] = sigma;
          }
        continue;
      }
      for (int v = std::max(int(s.v0), r0); v <= std::min(int(s.v1), r1); ++v) {
        const size_t row = size_t(v - r0) * size_t(W);
        const float dz = cy - (float(v) + 0.5f), nzdz = nz * dz;
        for (int u = s.u0; u <= s.u1; u += 4) {
          const V4f dy = cx - ((float(u) + kLanes) + 0.5f);
          const V4f nd = nxf + (ny * dy + nzdz);
          const V4f t = np / nd;
          const V4f ex = t * f - pcx, ey = t * dy - pcy, ez = t * dz - pcz;
          const V4f d2 = ex * ex + (ey * ey + ez * ez);
          const V4f depth = t * f;
          // The pixels' current winners (the buffer has 3 pixels of padding past the band).
          const size_t j = row + size_t(u);
          V4f pd, pd2, ps;
          V4i pv;
          std::memcpy(&pd, px_depth + j, sizeof(pd));
          std::memcpy(&pd2, px_d2 + j, sizeof(pd2));
          std::memcpy(&pv, band_vis.data() + j, sizeof(pv));
          std::memcpy(&ps, px_sigma + j, sizeof(ps));
          const V4f tol = 2.0f * Sqrt4(sigma * sigma + ps * ps) + 0.001f;
          // Nearer wins; within the tolerance of one depth, the nearer centre (no branch on
          // the lanes: their pattern is not predictable).
          const V4i lose =
              (pv != int32_t(kNoVis)) & ((depth > pd + tol) | ((depth >= pd - tol) & (d2 >= pd2)));
          const V4i take = (nd < edge) & ~(d2 > r2) & (kLaneIndex < (int(s.u1) - u + 1)) & ~lose;
          const V4i nd_bits = (take & V4i(depth)) | (~take & V4i(pd));
          const V4i nd2_bits = (take & V4i(d2)) | (~take & V4i(pd2));
          const V4i nv = (take & int32_t(i)) | (~take & pv);
          const V4i ns_bits = (take & V4i(V4f{sigma, sigma, sigma, sigma})) | (~take & V4i(ps));
          std::memcpy(px_depth + j, &nd_bits, sizeof(nd_bits));
          std::memcpy(px_d2 + j, &nd2_bits, sizeof(nd2_bits));
          std::memcpy(band_vis.data() + j, &nv, sizeof(nv));
          std::memcpy(px_sigma + j, &ns_bits, sizeof(ns_bits));
        }
      }
    }
    for (int v = r0; v <= r1; ++v)
      for (int u = 0; u < W; ++u)
        slots_[size_t(v) * size_t(W) + size_t(u)].c =
            band_vis[size_t(v - r0) * size_t(W) + size_t(u)];
  });
}

// Each pixel's measurement (normal, sigma, weight) and what it does with the surfel in its
// pixel: merge, see through it, or start a new surfel. Rows in parallel: a pixel reads the
// frame's points and the surfels as they were before the frame, and writes only its own slot.
void SurfelMap::Measure(const CameraIntrinsics& K, SurfelFrameStats* st) {
  const FusedMapOptions& fo = options_.fused;
  const SensorBelief& sb = fo.sensor;
  const int W = K.width, H = K.height;
  const float f = float(K.Focal());
  const int s = fo.normal_stride;
  const float cos_incidence = float(std::cos(fo.max_incidence));
  const float tan_consistent = float(std::min(std::tan(fo.max_incidence), 3.0));
  const float cos_normal = float(std::cos(fo.max_normal_angle));
  const float lateral_angle = float(sb.lateral_px / K.Focal());
  const float k_gate = float(fo.gate_sigmas);
  const float novel_distance = float(2.0 * size_);
  const float axial_a = float(sb.axial_a), axial_b = float(sb.axial_b);
  const float axial_c = float(sb.axial_c), quant = float(sb.quant_coefficient);
  const float min_sigma2 = float(sb.min_sigma * sb.min_sigma);
  const float stride_angle = float(s) / f;
  const float size_max = float(size_);  // footprints beyond: the largest radius code
  const size_t rows_per_chunk = 8;
  const size_t chunks = parallel::ChunkCount(size_t(H), rows_per_chunk);
  std::vector<size_t> unusable(chunks, 0), conflicting(chunks, 0);
  ForEachChunk(size_t(H), rows_per_chunk, threads_, [&](size_t c, size_t row0, size_t row1) {
    auto point = [&](int u, int v) -> const Eigen::Vector3f& {
      return pts_[size_t(v) * size_t(W) + size_t(u)];
    };
    auto range = [&](int u, int v) { return rng_[size_t(v) * size_t(W) + size_t(u)]; };
    for (int v = int(row0); v < int(row1); ++v) {
      for (int u = 0; u < W; ++u) {
        Slot& px = slots_[size_t(v) * size_t(W) + size_t(u)];
        const uint32_t vi = px.c;
        px.c = kSkip << kTypeShift;
        const float r0 = range(u, v);
        if (!(r0 > 0.0f)) continue;
        const Eigen::Vector3f& P = point(u, v);
        const Eigen::Vector3f ray = P * (1.0f / r0);
        const float depth = P.x();
        const float ax = axial_a + axial_b * (depth - axial_c) * (depth - axial_c);
        const float q = quant * depth * depth;
        const float base2 = ax * ax + q * q * (1.0f / 12.0f) + min_sigma2;
        // Neighbours on the same surface: within 3 sigma plus the step a surface tilted up to
        // ~72 deg makes over the stride.
        const float tol = 3.0f * std::sqrt(2.0f * base2) + r0 * stride_angle * tan_consistent;
        // The difference along one image axis: between the neighbours `s` away on both sides,
        // or at the image border between the pixel and the pixel 2 s inside; false when the
        // pixel is not consistent with them (a depth edge, or a flying pixel off their line).
        auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H; };
        // One side alone: the pixel and the pixels `step` and 2 `step` away on that side, the
        // middle one on the line through the other two; the difference over 2 step.
        auto one_sided = [&](int du, int dv, int sign, int step, Eigen::Vector3f* d) {
          const int u1 = u + sign * du * step, v1 = v + sign * dv * step;
          const int u2 = u + 2 * sign * du * step, v2 = v + 2 * sign * dv * step;
          if (!inside(u1, v1) || !inside(u2, v2)) return false;
          const float r1 = range(u1, v1), r2 = range(u2, v2);
          if (!(r1 > 0.0f) || !(r2 > 0.0f)) return false;
          if (std::abs(r1 - r0) > tol || std::abs(r2 - r1) > tol) return false;
          if (std::abs(r0 - 2.0f * r1 + r2) > tol) return false;
          *d = float(sign) * (point(u2, v2) - P);
          return true;
        };
        // The difference along one image axis: between the neighbours `s` away on both sides;
        // at the image border or a depth edge, along the one side that is consistent (`s`,
        // then 1 pixel: a thin leg or the rim of an object); false when no side is (a flying
        // pixel lies off both surfaces it blends).
        auto axis = [&](int du, int dv, Eigen::Vector3f* d) {
          const int um = u - du * s, vm = v - dv * s, up = u + du * s, vp = v + dv * s;
          if (inside(um, vm) && inside(up, vp)) {
            const float rm = range(um, vm), rp = range(up, vp);
            if (rm > 0.0f && rp > 0.0f && std::abs(rm - r0) <= tol && std::abs(rp - r0) <= tol &&
                std::abs(rm + rp - 2.0f * r0) <= tol) {
              *d = point(up, vp) - point(um, vm);
              return true;
            }
          }
          return one_sided(du, dv, 1, s, d) || one_sided(du, dv, -1, s, d) ||
                 (s > 1 && (one_sided(du, dv, 1, 1, d) || one_sided(du, dv, -1, 1, d)));
        };
        Eigen::Vector3f dx, dy;
        if (!axis(-1, 0, &dx) || !axis(0, -1, &dy)) {  // +u is -y (left), +v is -z (up)
          ++unusable[c];
          continue;
        }
        Eigen::Vector3f nb = dx.cross(dy);
        const float nn = nb.norm();
        if (!(nn > 0.0f)) {
          ++unusable[c];
          continue;
        }
        nb *= 1.0f / nn;
        if (nb.dot(ray) > 0) nb = -nb;
        const float cos_i = -nb.dot(ray);
        if (cos_i < cos_incidence) {
          ++unusable[c];
          continue;
        }
        // Range sigma along the ray: axial and quantisation on the depth, and the lateral
        // displacement of the ray, which on a surface tilted by theta moves the range by
        // r * dphi * tan(theta).
        const float tan_i = std::sqrt(std::max(0.0f, 1.0f - cos_i * cos_i)) / cos_i;
        const float lat = r0 * lateral_angle * tan_i;
        const float sigma_ray2 = base2 + lat * lat;
        // Weight from the sigma along the normal, the error the map is scored by.
        const float w = 1.0f / (sigma_ray2 * cos_i * cos_i);
        // The radius of its footprint (1.5 pixels on the surface) and the range, as codes.
        const float footprint = 1.5f * r0 / (f * cos_i);
        const uint8_t radius_code =
            footprint >= size_max ? code_max_ : MeasuredRadiusCode(footprint);
        const uint32_t normal = EncodeNormal24(nb) | (uint32_t(RangeCode(r0)) << 24);
        uint32_t code = (kNewType << kTypeShift) | (uint32_t(radius_code) << kRadiusShift);
        if (vi != kNoVis) {
          const Visible& vs = vis_[vi];
          const Eigen::Vector3f& ps = vs.pc;
          const Eigen::Vector3f& ns = vs.nc;
          const float rs = radius_[vs.radius], sigma_s = FromBf16(vs.sigma);
          const float denom = ns.dot(ray);
          const float den = std::max(std::abs(denom), 0.25f);
          const float ts = std::abs(denom) >= 0.25f ? ns.dot(ps) / denom : ps.dot(ray);
          const float lateral = (ts * ray - ps).norm();
          float gap = std::abs(r0 - ps.norm());
          if (lateral <= 1.5f * rs) {
            const float delta = r0 - ts;
            gap = std::abs(delta);
            const float gate = k_gate * std::sqrt(sigma_ray2 + (sigma_s / den) * (sigma_s / den));
            if (std::abs(delta) <= gate) {
              if (ns.dot(nb) >= cos_normal) {
                px.a = w;
                px.b = normal;
                px.c = (kMergeType << kTypeShift) | (uint32_t(radius_code) << kRadiusShift) | vi;
              } else {
                ++conflicting[c];
              }
              continue;
            }
            if (delta > gate && lateral <= rs) code |= kViolatedBit | vi;  // seen through
          }
          if (gap <= novel_distance) code |= kNearBit;
        }
        px.a = w;
        px.b = normal;
        px.c = code;
      }
    }
  });
  for (size_t c = 0; c < chunks; ++c) {
    st->unusable += unusable[c];
    st->conflicting += conflicting[c];
  }
}

// The pixels that merged nowhere, in pixel order, binned on a grid of side surfel_size into new
// surfels.
void SurfelMap::Gather(const Eigen::Isometry3d& world_from_body, const CameraIntrinsics& K,
                       SurfelFrameStats* st) {
  const int W = K.width, H = K.height;
  const Eigen::Matrix3d R = world_from_body.linear();
  const Eigen::Vector3d t = world_from_body.translation();
  const size_t last_fresh = fresh_.size();
  fresh_.clear();
  fresh_.reserve(last_fresh + last_fresh / 8);
  fresh_index_.Clear();
  fresh_origin_ = t;
  const size_t npix = size_t(W) * size_t(H);
  uint64_t last_key = CellHashTable::kEmpty;
  uint32_t last_fi = 0;
  for (size_t k = 0; k < npix; ++k) {
    const Slot& px = slots_[k];
    if ((px.c >> kTypeShift) != kNewType) continue;
    const Eigen::Vector3d P = pts_[k].cast<double>();
    const Eigen::Vector3d n = DecodeNormal24(px.b).normalized().cast<double>();
    const float w = px.a;
    const Eigen::Vector3d pw = R * P + t, nw = R * n;
    const Eigen::Vector3i key(FastFloor(pw.x() * inv_bin_), FastFloor(pw.y() * inv_bin_),
                              FastFloor(pw.z() * inv_bin_));
    if ((key.array().abs() >= kCellIndexLimit).any()) {
      ++st->invalid;
      continue;
    }
    bool inserted = false;
    const uint64_t packed = PackCellKey(key);
    if (packed != last_key) {  // neighbouring pixels mostly fall in the same voxel
      last_key = packed;
      last_fi = fresh_index_.FindOrInsert(packed, uint32_t(fresh_.size()), &inserted);
    }
    const uint32_t fi = last_fi;
    const Eigen::Vector3f pl = (pw - t).cast<float>();
    if (inserted) {
      fresh_.emplace_back();
      fresh_.back().p0 = pl;
    }
    NewSurfel& ns = fresh_[fi];
    ns.sum_wd += w * (pl - ns.p0);
    ns.sum_wn += w * nw.cast<float>();
    ns.sum_w += w;
    ns.radius = std::min(ns.radius, uint8_t((px.c >> kRadiusShift) & kRadiusMask));
    ns.range = std::min(ns.range, uint8_t(px.b >> 24));
    ns.near = ns.near || (px.c & kNearBit);
  }
}

// Per surfel in view, in parallel over fixed chunks of vis_: its frame's merges summed (in pixel
// order) and applied, or its violation.
// The weighted mean of the surfel and the frame's measurements merged into it (ElasticFusion
// eq. 5-6, with the weight 1/sigma^2 for their confidence): p' = (W p + sum w q) / (W + sum w),
// W = 1/sigma_s^2, the normal likewise, the radius the smallest. A surfel seen through and not
// merged in the same frame loses a confirmation; unconfirmed, it is removed. Each surfel writes
// only its own storage; what the blocks count (bounds, confirmations, the dead) is updated after,
// in chunk order.
void SurfelMap::Merge(const Eigen::Isometry3d& world_from_body, const CameraIntrinsics& K,
                      SurfelFrameStats* st) {
  const uint32_t confirm = uint32_t(options_.fused.confirm_frames);
  const uint32_t timeout = uint32_t(options_.fused.timeout_frames);
  const Eigen::Matrix3d R = world_from_body.linear();
  // The pixels that merged into or saw through each surfel, in pixel order (a counting sort;
  // the splat's band lists are free again): pixel_start_[i + 1] .. pixel_start_[i + 2] before
  // the fill, pixel_start_[i] .. pixel_start_[i + 1] after it.
  const size_t npix = size_t(K.width) * size_t(K.height);
  auto surfel_of = [&](uint32_t c) -> uint32_t {
    const uint32_t type = c >> kTypeShift;
    if (type == kMergeType || (type == kNewType && (c & kViolatedBit))) return c & kVisMask;
    return kNone;
  };
  std::vector<uint32_t>& start = band_start_;
  std::vector<uint32_t>& items = band_items_;
  start.assign(vis_.size() + 2, 0);
  for (size_t k = 0; k < npix; ++k) {
    const uint32_t i = surfel_of(slots_[k].c);
    if (i != kNone) ++start[i + 2];
  }
  for (size_t i = 2; i < start.size(); ++i) start[i] += start[i - 1];
  items.resize(start.back());
  for (size_t k = 0; k < npix; ++k) {
    const uint32_t i = surfel_of(slots_[k].c);
    if (i != kNone) items[start[i + 1]++] = uint32_t(k);
  }
  const size_t chunk = 256;
  const size_t chunks = parallel::ChunkCount(vis_.size(), chunk);
  std::vector<size_t> merged(chunks, 0), violations(chunks, 0);
  ForEachChunk(vis_.size(), chunk, threads_, [&](size_t c, size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      Visible& vs = vis_[i];
      Eigen::Vector3f swd = Eigen::Vector3f::Zero();  // sum of w (q - pc)
      Eigen::Vector3f swn = Eigen::Vector3f::Zero();  // sum of w n
      float sw = 0.0f;
      uint8_t radius_code = 0xFF, range_code = 0xFF;
      bool violated = false;
      for (uint32_t it = start[i]; it < start[i + 1]; ++it) {
        const uint32_t k = items[it];
        const Slot& px = slots_[k];
        if ((px.c >> kTypeShift) != kMergeType) {
          violated = true;
          ++violations[c];
          continue;
        }
        const float w = px.a;
        swd += w * (pts_[k] - vs.pc);
        swn += w * DecodeNormal24(px.b).normalized();
        sw += w;
        radius_code = std::min(radius_code, uint8_t((px.c >> kRadiusShift) & kRadiusMask));
        range_code = std::min(range_code, uint8_t(px.b >> 24));
        ++merged[c];
      }
      if (sw == 0.0f && !violated) continue;
      Block& b = blocks_[vs.id >> kSlotBits];
      Packed& s = b.s[vs.id & (kMaxSlots - 1)];
      const bool was = Confirmed(s);
      uint8_t event = 0;
      if (sw > 0.0f) {
        Eigen::Vector3d p;
        Decode(b, s, &p);
        const double sigma = FromBf16(s.sigma);
        const double Ws = 1.0 / (sigma * sigma), sum = Ws + double(sw);
        p += R * (swd.cast<double>() / sum);
        EncodePosition(b, p, &s);
        const Eigen::Vector3d ns = DecodeNormal12(s.n).cast<double>();
        EncodeNormal12((Ws * ns + R * swn.cast<double>()).normalized(), s.n);
        s.sigma = ToBf16(float(1.0 / std::sqrt(sum)));
        s.bits =
            uint8_t((s.bits & ~kRadiusMask) | std::min(uint8_t(s.bits & kRadiusMask), radius_code));
        s.range = std::min(s.range, range_code);
        if (s.count < 255) ++s.count;
        event = kMoved;
        if (!was && Confirmed(s)) event |= kConfirmedNow;
      } else {  // seen through, not merged
        s.bits &= uint8_t(~(kNovel | kKept));
        if (s.count >= confirm)
          --s.count;
        else
          s.count = 0;  // an unconfirmed or kept single-view surfel: contradicted
        if (was && !Confirmed(s)) {
          event |= kUnconfirmedNow;
          s.first = uint16_t(frame_);  // a new chance of timeout_frames
        }
        if (s.count == 0) event |= kDiedNow;
      }
      vs.event = event;
    }
  });
  for (size_t c = 0; c < chunks; ++c) {
    st->merged += merged[c];
    st->violations += violations[c];
  }
  for (const Visible& t : vis_) {  // in vis_ order
    if (t.event == 0) continue;
    Block& b = blocks_[t.id >> kSlotBits];
    if (t.event & kMoved) {
      const Packed& s = b.s[t.id & (kMaxSlots - 1)];
      for (int a = 0; a < 3; ++a) {
        b.lo[a] = std::min(b.lo[a], s.p[a]);
        b.hi[a] = std::max(b.hi[a], s.p[a]);
      }
    }
    if (t.event & kConfirmedNow) {
      ++num_confirmed_;
      --b.tentative;
    }
    if (t.event & kUnconfirmedNow) {
      --num_confirmed_;
      ++b.tentative;
      b.expiry = std::min(b.expiry, frame_ + timeout);
    }
    if (t.event & kDiedNow) ++b.dead;
  }
}

void SurfelMap::Create(SurfelFrameStats* st) {
  const uint32_t confirm = uint32_t(options_.fused.confirm_frames);
  const uint32_t timeout = uint32_t(options_.fused.timeout_frames);
  for (const NewSurfel& n : fresh_) {
    const Eigen::Vector3d p = fresh_origin_ + (n.p0 + n.sum_wd / n.sum_w).cast<double>();
    const uint32_t bi = BlockOf(p);
    Block& b = blocks_[bi];
    if (b.s.size() >= kMaxSlots) continue;  // a full block (never on a 0.5 m block at r >= 1 mm)
    Packed s{};
    Encode(&b, p, &s);
    EncodeNormal12(n.sum_wn.cast<double>().normalized(), s.n);
    s.bits = uint8_t(n.radius | (n.near ? 0 : kNovel));
    s.sigma = ToBf16(float(1.0 / std::sqrt(double(n.sum_w))));
    s.first = uint16_t(frame_);
    s.count = 1;
    s.range = n.range;
    if (b.s.size() == b.s.capacity())  // grow by an eighth: the slack stays small
      b.s.reserve(b.s.size() + std::max<size_t>(8, b.s.size() / 8));
    b.s.push_back(s);
    ++num_surfels_;
    if (confirm <= 1) {
      ++num_confirmed_;
    } else {
      ++b.tentative;
      b.expiry = std::min(b.expiry, frame_ + timeout);
    }
    ++st->created;
  }
}

// Removes the dead surfels and the unconfirmed ones older than timeout_frames (keeping, with
// keep_novel, the novel ones whose sigma is small enough). Only blocks with something due; blocks
// in parallel (each touches only its own surfels), their counts summed in chunk order.
void SurfelMap::Sweep(SurfelFrameStats* st) {
  const FusedMapOptions& fo = options_.fused;
  const uint16_t now = uint16_t(frame_);
  const uint32_t timeout = uint32_t(fo.timeout_frames);
  const float keep_sigma = float(fo.keep_max_sigma);
  struct Counts {
    size_t removed = 0, kept = 0;
  };
  const size_t chunk = 64;
  const size_t chunks = parallel::ChunkCount(blocks_.size(), chunk);
  std::vector<Counts> counts(chunks);
  ForEachChunk(blocks_.size(), chunk, threads_, [&](size_t c, size_t b0, size_t b1) {
    Counts& n = counts[c];
    for (size_t bi = b0; bi < b1; ++bi) {
      Block& b = blocks_[bi];
      if (b.dead == 0 && (b.tentative == 0 || frame_ < b.expiry)) continue;
      size_t out = 0;
      uint32_t expiry = kNever;
      for (int a = 0; a < 3; ++a) {
        b.lo[a] = 65535;
        b.hi[a] = 0;
      }
      for (size_t i = 0; i < b.s.size(); ++i) {
        Packed s = b.s[i];
        bool remove = s.count == 0;
        if (!remove && !Confirmed(s)) {
          const uint32_t age = uint16_t(now - s.first);
          if (age >= timeout) {
            if (fo.keep_novel && (s.bits & kNovel) && FromBf16(s.sigma) <= keep_sigma) {
              s.bits |= kKept;
              --b.tentative;
              ++n.kept;
            } else {
              remove = true;
            }
          } else {
            expiry = std::min(expiry, frame_ + (timeout - age));
          }
        }
        if (remove) {
          --b.tentative;  // a dead surfel is unconfirmed
          ++n.removed;
          continue;
        }
        for (int a = 0; a < 3; ++a) {
          b.lo[a] = std::min(b.lo[a], s.p[a]);
          b.hi[a] = std::max(b.hi[a], s.p[a]);
        }
        b.s[out++] = s;
      }
      b.s.resize(out);
      // Removed surfels give their memory back (a block that held many unconfirmed ones would
      // otherwise keep its peak capacity).
      if (b.s.capacity() > out + out / 4 + 16) b.s.shrink_to_fit();
      b.dead = 0;
      b.expiry = expiry;
    }
  });
  for (const Counts& n : counts) {
    num_surfels_ -= n.removed;
    num_confirmed_ += n.kept;
    st->removed += n.removed;
    st->kept += n.kept;
  }
}

SurfelFrameStats SurfelMap::InsertFrame(const std::vector<Eigen::Vector3d>& body_points,
                                        const Eigen::Isometry3d& world_from_body,
                                        const CameraIntrinsics& K) {
  SurfelFrameStats st;
  st.received = body_points.size();
  // Wall time of each stage (StageTimes): a few clock reads a frame.
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&clock](double* ms) {
    const auto now = std::chrono::steady_clock::now();
    *ms = std::chrono::duration<double, std::milli>(now - clock).count();
    clock = now;
  };
  const int W = K.width, H = K.height;
  const size_t npix = size_t(W) * size_t(H);
  const double f = K.Focal(), cx = W / 2.0, cy = H / 2.0;

  // 1. The frame's points back to the pixels whose rays they lie on (the nearest per pixel).
  pts_.assign(npix, Eigen::Vector3f::Zero());
  rng_.assign(npix, 0.0f);
  slots_.resize(npix);
  constexpr uint32_t kNoPixel = std::numeric_limits<uint32_t>::max();
  // The pixel of a point, or kNoPixel when it is invalid or outside the image.
  auto pixel_of = [&](const Eigen::Vector3d& p) -> uint32_t {
    if (!p.allFinite() || !(p.x() > 0.0)) return kNoPixel;
    const double uf = cx - f * p.y() / p.x() - 0.5, vf = cy - f * p.z() / p.x() - 0.5;
    if (!(uf > -0.5 && uf < W - 0.5 && vf > -0.5 && vf < H - 0.5)) return kNoPixel;
    return uint32_t(size_t(RoundHalfAway(vf)) * size_t(W) + size_t(RoundHalfAway(uf)));
  };
  auto keep_nearest = [&](uint32_t k, float r, const Eigen::Vector3d& p) {
    if (rng_[k] == 0.0f || r < rng_[k]) {
      rng_[k] = r;
      pts_[k] = p.cast<float>();
    }
  };
  if (body_points.size() <= npix) {
    // The pixel and range of each point in parallel, into the slots (free until the splat);
    // the nearest per pixel kept in point order.
    ForEachChunk(body_points.size(), 4096, threads_, [&](size_t, size_t i0, size_t i1) {
      for (size_t i = i0; i < i1; ++i) {
        const uint32_t k = pixel_of(body_points[i]);
        slots_[i].c = k;
        if (k != kNoPixel) slots_[i].a = float(body_points[i].norm());
      }
    });
    for (size_t i = 0; i < body_points.size(); ++i) {
      const uint32_t k = slots_[i].c;
      if (k == kNoPixel)
        ++st.invalid;
      else
        keep_nearest(k, slots_[i].a, body_points[i]);
    }
  } else {
    for (const Eigen::Vector3d& p : body_points) {
      const uint32_t k = pixel_of(p);
      if (k == kNoPixel)
        ++st.invalid;
      else
        keep_nearest(k, float(p.norm()), p);
    }
  }
  // The deepest measurement of each tile, and over each tile's neighbours (a surfel's splat
  // reaches at most kMaxSplat pixels from its centre).
  const int tw = (W + kTile - 1) / kTile, th = (H + kTile - 1) / kTile;
  const int cw = (W + kCoarse - 1) / kCoarse, ch = (H + kCoarse - 1) / kCoarse;
  tile_raw_.assign(size_t(tw) * size_t(th), -1.0f);
  coarse_max_.assign(size_t(cw) * size_t(ch), -1.0f);
  ForEachChunk(size_t(th), 1, threads_, [&](size_t ty, size_t, size_t) {  // rows of tiles
    for (int v = int(ty) * kTile; v < std::min(H, (int(ty) + 1) * kTile); ++v)
      for (int u = 0; u < W; ++u) {
        const float d = pts_[size_t(v) * size_t(W) + size_t(u)].x();
        if (!(d > 0.0f)) continue;
        float& t = tile_raw_[ty * size_t(tw) + size_t(u / kTile)];
        t = std::max(t, d);
      }
  });
  tile_max_.assign(tile_raw_.size(), -1.0f);
  for (int ty = 0; ty < th; ++ty)
    for (int tx = 0; tx < tw; ++tx) {
      const float t = tile_raw_[size_t(ty) * size_t(tw) + size_t(tx)];
      float& c =
          coarse_max_[size_t(ty * kTile / kCoarse) * size_t(cw) + size_t(tx * kTile / kCoarse)];
      c = std::max(c, t);
      float m = -1.0f;
      for (int y = std::max(0, ty - 1); y <= std::min(th - 1, ty + 1); ++y)
        for (int x = std::max(0, tx - 1); x <= std::min(tw - 1, tx + 1); ++x)
          m = std::max(m, tile_raw_[size_t(y) * size_t(tw) + size_t(x)]);
      tile_max_[size_t(ty) * size_t(tw) + size_t(tx)] = m;
    }

  // 2. The surfels in view and their index map.
  lap(&stage_ms_.prepare);
  Project(world_from_body.inverse(), K);
  lap(&stage_ms_.project);
  Splat(K);
  lap(&stage_ms_.splat);
  // 3. Each pixel's measurement, then merges, violations and new surfels.
  Measure(K, &st);
  lap(&stage_ms_.measure);
  Merge(world_from_body, K, &st);
  lap(&stage_ms_.merge);
  Gather(world_from_body, K, &st);
  lap(&stage_ms_.gather);
  Create(&st);
  Sweep(&st);
  lap(&stage_ms_.update);
  // The surfels in view and the new surfels of a frame vary: give back what a frame with many
  // more left (the first frame of a map makes tens of thousands of new surfels, later ones a
  // few thousand).
  if (band_items_.capacity() > band_items_.size() + band_items_.size() / 8 + 256)
    band_items_.shrink_to_fit();
  if (fresh_.capacity() > fresh_.size() + fresh_.size() / 4 + 256) {
    fresh_.shrink_to_fit();
    if (fresh_index_.capacity() > 8 * fresh_.size() + 64) fresh_index_ = CellHashTable();
  }
  ++frame_;
  return st;
}

size_t SurfelMap::ScratchBytes() const {
  size_t bytes = fresh_index_.Bytes() + kHeapBlockOverhead;
  bytes +=
      pts_.capacity() * sizeof(Eigen::Vector3f) + rng_.capacity() * sizeof(float) +
      (tile_max_.capacity() + tile_raw_.capacity() + coarse_max_.capacity()) * sizeof(float) +
      slots_.capacity() * sizeof(Slot) + vis_.capacity() * sizeof(Visible) +
      (band_start_.capacity() + band_items_.capacity() + band_fill_.capacity()) * sizeof(uint32_t) +
      fresh_.capacity() * sizeof(NewSurfel) + 12 * kHeapBlockOverhead;
  bytes += chunk_vis_.capacity() * sizeof(std::vector<Visible>) + kHeapBlockOverhead;
  for (const std::vector<Visible>& c : chunk_vis_)
    if (c.capacity() > 0) bytes += c.capacity() * sizeof(Visible) + kHeapBlockOverhead;
  return bytes;
}

size_t SurfelMap::Bytes() const {
  size_t bytes = sizeof(*this) + block_index_.Bytes() + kHeapBlockOverhead;
  bytes += blocks_.capacity() * sizeof(Block) + kHeapBlockOverhead;
  for (const Block& b : blocks_)
    if (b.s.capacity() > 0) bytes += b.s.capacity() * sizeof(Packed) + kHeapBlockOverhead;
  return bytes + ScratchBytes();
}

std::vector<SurfelValue> SurfelMap::Surfels(bool all) const {
  std::vector<SurfelValue> out;
  out.reserve(all ? num_surfels_ : num_confirmed_);
  for (const Block& b : blocks_)
    for (const Packed& s : b.s) {
      if (s.count == 0) continue;
      const bool confirmed = Confirmed(s);
      if (!all && !confirmed) continue;
      SurfelValue v;
      Decode(b, s, &v.position);
      v.normal = DecodeNormal12(s.n).cast<double>();
      v.radius = size_ * (0.6 + 0.4 * double(s.bits & kRadiusMask) / 63.0);
      v.sigma = FromBf16(s.sigma);
      v.count = s.count;
      v.range = 0.05 * s.range;
      v.confirmed = confirmed;
      v.kept = (s.bits & kKept) != 0;
      out.push_back(v);
    }
  return out;
}

}  // namespace ceilsim
