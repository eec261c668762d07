#include "ceilsim/eval/seen_surface.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "ceilsim/core/parallel_chunks.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ceilsim::eval {
namespace {

constexpr int kIndexLimit = (1 << 20) - 2;  // |index| < 2^20: three biased 21-bit fields
constexpr int64_t kBias = int64_t(1) << 20;
constexpr uint64_t kNoKey = ~uint64_t(0);  // no packed key has all 64 bits set
constexpr uint64_t kField = (uint64_t(1) << 21) - 1;
constexpr size_t kMaxBlocks = size_t(1) << 24;  // a directory of at most 64 MB

uint64_t Pack(int i, int j, int k) {
  return (uint64_t(i + kBias) << 42) | (uint64_t(j + kBias) << 21) | uint64_t(k + kBias);
}

// floor(q) clamped to +-kIndexLimit: the integer part, minus one for a negative fraction
// (exact for |q| < kIndexLimit, where the int conversion is exact).
inline int ClampedFloor(double q) {
  if (!(q > -double(kIndexLimit))) return -kIndexLimit;  // NaN cannot occur: v finite, r > 0
  if (!(q < double(kIndexLimit))) return kIndexLimit;
  const int t = int(q);
  return t - (q < double(t));
}

// The pixel's point in the world: the one expression both passes use (so the same bits).
Eigen::Vector3d PixelPoint(const Eigen::Isometry3d& T, float d, const Eigen::Vector3d& ray) {
  return T * (double(d) * ray);
}

}  // namespace

SeenSurface::SeenSurface(double voxel, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
    : voxel_(voxel) {
  assert(voxel > 0.0);
  Eigen::Vector3i first, last;
  for (int a = 0; a < 3; ++a) {
    first[a] = std::max(-kIndexLimit, Index(std::min(lo[a], hi[a])) - 1);
    last[a] = std::min(kIndexLimit, Index(std::max(lo[a], hi[a])) + 1);
  }
  const Eigen::Vector3i blocks = (last - first) / 8 + Eigen::Vector3i::Ones();
  const double count = double(blocks.x()) * double(blocks.y()) * double(blocks.z());
  if (std::isfinite(lo.sum() + hi.sum()) && count <= double(kMaxBlocks)) {
    lo_ = first;
    blocks_ = blocks;
    directory_.assign(size_t(count), -1);
  }
}

int SeenSurface::Index(double v) const { return ClampedFloor(v / voxel_); }

bool SeenSurface::Mark(int i, int j, int k) {
  const int a = i - lo_.x(), b = j - lo_.y(), c = k - lo_.z();
  if (a >= 0 && b >= 0 && c >= 0 && a < 8 * blocks_.x() && b < 8 * blocks_.y() &&
      c < 8 * blocks_.z()) {
    const size_t block =
        size_t(a >> 3) +
        size_t(blocks_.x()) * (size_t(b >> 3) + size_t(blocks_.y()) * size_t(c >> 3));
    int32_t& at = directory_[block];
    if (at < 0) {
      at = int32_t(bits_.size() / 8);
      bits_.resize(bits_.size() + 8, 0);
    }
    uint64_t& word = bits_[size_t(at) * 8 + size_t(c & 7)];
    const uint64_t bit = uint64_t(1) << ((a & 7) | ((b & 7) << 3));
    const bool fresh = (word & bit) == 0;
    word |= bit;
    return fresh;
  }
  return outside_.insert(Pack(i, j, k)).second;
}

void SeenSurface::AddImage(const ImageF& range, const std::vector<Eigen::Vector3d>& rays,
                           const Eigen::Isometry3d& T, int threads) {
  const int W = range.width, H = range.height;
  const size_t n = size_t(W) * size_t(H);
  assert(rays.size() == n);
  keys_.resize(n);
#if defined(__SSE2__)
  const __m128d side = _mm_set1_pd(voxel_);
#endif
  // 1. Every pixel's voxel key, rows in chunks on any number of threads (each writes its own).
  parallel::ForEachChunk(size_t(H), 16, parallel::ResolveThreads(threads),
                         [&](size_t, size_t row0, size_t row1) {
                           for (size_t i = row0 * size_t(W); i < row1 * size_t(W); ++i) {
                             const float d = range.data[i];
                             if (!(d > 0.0f) || !std::isfinite(d)) {
                               keys_[i] = kNoKey;
                               continue;
                             }
                             const Eigen::Vector3d p = PixelPoint(T, d, rays[i]);
                             double qx, qy;
#if defined(__SSE2__)
                             // Two of the three divisions at once (the same IEEE quotients).
                             const __m128d q = _mm_div_pd(_mm_set_pd(p.y(), p.x()), side);
                             qx = _mm_cvtsd_f64(q), qy = _mm_cvtsd_f64(_mm_unpackhi_pd(q, q));
#else
                             qx = p.x() / voxel_, qy = p.y() / voxel_;
#endif
                             keys_[i] = Pack(ClampedFloor(qx), ClampedFloor(qy),
                                             ClampedFloor(p.z() / voxel_));
                           }
                         });
  // 2. The voxels in pixel order. A key equal to the previous valid pixel's or to the pixel
  // above's was visited already: skipping it changes nothing.
  uint64_t previous = kNoKey;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t key = keys_[i];
    if (key == kNoKey || key == previous) continue;
    previous = key;
    if (i >= size_t(W) && keys_[i - size_t(W)] == key) continue;
    if (Mark(int(int64_t(key >> 42) - kBias), int(int64_t((key >> 21) & kField) - kBias),
             int(int64_t(key & kField) - kBias)))
      points_.push_back(PixelPoint(T, range.data[i], rays[i]));
  }
}

void SeenSurface::Clear() {
  std::fill(directory_.begin(), directory_.end(), -1);
  bits_.clear();
  outside_.clear();
  points_.clear();
}

}  // namespace ceilsim::eval
