#include "ceilsim/mapping/surfel_map.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>

namespace ceilsim {

namespace {

constexpr double kStep = SurfelMap::kBlockSide / 32768.0;  // position quantum, 15 um
constexpr uint32_t kSlotBits = 15;
constexpr uint32_t kMaxSlots = 1u << kSlotBits;
constexpr uint32_t kNoSurfel = 0xFFFFFFFFu;
constexpr size_t kHeapBlockOverhead = 16;

enum Flag : uint8_t { kMerged = 1, kViolated = 2, kTouched = 4, kDead = 8 };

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
// independent unit vectors", section 3.4).
inline void EncodeNormal(const Eigen::Vector3d& n, int16_t out[2]) {
  const double l1 = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
  double x = n.x() / l1, y = n.y() / l1;
  if (n.z() < 0) {
    const double ox = x, oy = y;
    x = (1.0 - std::abs(oy)) * (ox >= 0 ? 1.0 : -1.0);
    y = (1.0 - std::abs(ox)) * (oy >= 0 ? 1.0 : -1.0);
  }
  out[0] = int16_t(std::lround(std::clamp(x, -1.0, 1.0) * 32767.0));
  out[1] = int16_t(std::lround(std::clamp(y, -1.0, 1.0) * 32767.0));
}
inline Eigen::Vector3f DecodeNormalUnnormalized(const int16_t in[2]) {
  float x = float(in[0]) * (1.0f / 32767.0f), y = float(in[1]) * (1.0f / 32767.0f);
  const float z = 1.0f - std::abs(x) - std::abs(y);
  if (z < 0) {
    const float ox = x, oy = y;
    x = (1.0f - std::abs(oy)) * (ox >= 0 ? 1.0f : -1.0f);
    y = (1.0f - std::abs(ox)) * (oy >= 0 ? 1.0f : -1.0f);
  }
  return Eigen::Vector3f(x, y, z);
}
inline Eigen::Vector3f DecodeNormal(const int16_t in[2]) {
  float x = float(in[0]) * (1.0f / 32767.0f), y = float(in[1]) * (1.0f / 32767.0f);
  const float z = 1.0f - std::abs(x) - std::abs(y);
  if (z < 0) {
    const float ox = x, oy = y;
    x = (1.0f - std::abs(oy)) * (ox >= 0 ? 1.0f : -1.0f);
    y = (1.0f - std::abs(ox)) * (oy >= 0 ? 1.0f : -1.0f);
  }
  return Eigen::Vector3f(x, y, z).normalized();
}

inline uint8_t RangeCode(double range) {
  return uint8_t(std::min(255.0, std::round(range / 0.05)));
}

}  // namespace

SurfelMap::SurfelMap(const PointMapOptions& options) : options_(options) {
  assert(options.fused.surfel_size > 0);
  size_ = options_.fused.surfel_size;
  inv_bin_ = 1.0 / size_;
}

void SurfelMap::Clear() {
  blocks_.clear();
  block_index_.Clear();
  num_surfels_ = num_confirmed_ = 0;
  frame_ = 0;
  touched_.clear();
  fresh_.clear();
  fresh_index_.Clear();
}

void SurfelMap::Decode(const Block& b, const Packed& s, Eigen::Vector3d* p) const {
  const Eigen::Vector3d origin = b.index.cast<double>() * kBlockSide;
  *p = origin + kStep * Eigen::Vector3d(double(s.p[0]) - 16384.0, double(s.p[1]) - 16384.0,
                                        double(s.p[2]) - 16384.0);
}

void SurfelMap::Encode(const Block& b, const Eigen::Vector3d& p, Packed* s) const {
  const Eigen::Vector3d q = (p - b.index.cast<double>() * kBlockSide) / kStep;
  for (int a = 0; a < 3; ++a)  // a surfel may drift a quarter block out of its block
    s->p[a] = uint16_t(std::clamp(std::lround(q[a]) + 16384L, 0L, 65535L));
}

uint32_t SurfelMap::BlockOf(const Eigen::Vector3d& p) {
  const Eigen::Vector3i bi(FastFloor(p.x() / kBlockSide), FastFloor(p.y() / kBlockSide),
                           FastFloor(p.z() / kBlockSide));
  bool inserted = false;
  const uint32_t index =
      block_index_.FindOrInsert(PackCellKey(bi), uint32_t(blocks_.size()), &inserted);
  if (inserted) {
    blocks_.emplace_back();
    blocks_.back().index = bi;
  }
  return index;
}

void SurfelMap::Touch(uint32_t id, uint8_t flag) {
  Packed& s = blocks_[id >> kSlotBits].s[id & (kMaxSlots - 1)];
  if (!(s.flags & kTouched)) touched_.push_back(id);
  s.flags |= uint8_t(flag | kTouched);
}

// The weighted mean of the surfel and the measurement (ElasticFusion eq. 5-6, with the weight
// 1/sigma^2 for their confidence): p' = (W p + w q) / (W + w), W = 1/sigma_s^2.
void SurfelMap::Merge(uint32_t id, const Eigen::Vector3d& q, const Eigen::Vector3d& n, double w,
                      double radius, double range) {
  Block& b = blocks_[id >> kSlotBits];
  Packed& s = b.s[id & (kMaxSlots - 1)];
  Eigen::Vector3d p;
  Decode(b, s, &p);
  const double sigma = FromBf16(s.sigma);
  const double W = 1.0 / (sigma * sigma), sum = W + w;
  p += (q - p) * (w / sum);
  Encode(b, p, &s);
  const Eigen::Vector3d ns = DecodeNormal(s.n).cast<double>();
  EncodeNormal((W * ns + w * n).normalized(), s.n);
  s.sigma = ToBf16(float(1.0 / std::sqrt(sum)));
  s.radius = ToBf16(std::min(FromBf16(s.radius), float(radius)));
  s.range = std::min(s.range, RangeCode(range));
  const uint16_t now = uint16_t(frame_);
  if (s.last != now || s.count == 0) {
    s.last = now;
    const uint32_t confirm = uint32_t(options_.fused.confirm_frames);
    if (s.count < 255) ++s.count;
    if (s.count == confirm) {
      ++num_confirmed_;
      --b.tentative;
    }
  }
  Touch(id, kMerged);
}

void SurfelMap::Splat(const Eigen::Isometry3d& camera_from_world, const CameraIntrinsics& K) {
  const int W = K.width, H = K.height;
  const float f = float(K.Focal()), cx = float(W / 2.0), cy = float(H / 2.0);
  const Eigen::Matrix3f R = camera_from_world.linear().cast<float>();
  const Eigen::Vector3d cam = camera_from_world.inverse().translation();
  // A block's bounding sphere, with the quarter block its surfels may drift out.
  const double rho = 0.75 * kBlockSide * std::sqrt(3.0) + size_;
  const double tan_h = (W / 2.0) / double(f), tan_v = (H / 2.0) / double(f);
  const double sec_h = std::sqrt(1 + tan_h * tan_h), sec_v = std::sqrt(1 + tan_v * tan_v);
  const double far = K.max_range + rho;
  const float max_splat = 8.0f;  // pixels: a surfel nearer than r f / 8 covers a few only
  for (uint32_t bi = 0; bi < blocks_.size(); ++bi) {
    const Block& b = blocks_[bi];
    const Eigen::Vector3d centre =
        (b.index.cast<double>() + Eigen::Vector3d::Constant(0.5)) * kBlockSide;
    const Eigen::Vector3d c = camera_from_world * centre;
    if (c.x() < -rho || c.x() > far) continue;
    if (std::abs(c.y()) > c.x() * tan_h + rho * sec_h) continue;
    if (std::abs(c.z()) > c.x() * tan_v + rho * sec_v) continue;
    // Block-relative arithmetic in float keeps the precision of the 15 um grid.
    const Eigen::Vector3d origin = b.index.cast<double>() * kBlockSide;
    const Eigen::Vector3f o = (camera_from_world * origin).cast<float>();
    const Eigen::Vector3f eye = (cam - origin).cast<float>();
    const float step = float(kStep);
    for (uint32_t slot = 0; slot < b.s.size(); ++slot) {
      const Packed& s = b.s[slot];
      if (s.flags & kDead) continue;
      const Eigen::Vector3f local(step * (float(s.p[0]) - 16384.0f),
                                  step * (float(s.p[1]) - 16384.0f),
                                  step * (float(s.p[2]) - 16384.0f));
      const Eigen::Vector3f pc = o + R * local;
      if (pc.x() < 0.05f) continue;
      const Eigen::Vector3f n = DecodeNormalUnnormalized(s.n);
      if (n.dot(eye - local) <= 0.0f) continue;  // seen from behind
      const float inv = 1.0f / pc.x();
      const float uf = cx - f * pc.y() * inv - 0.5f, vf = cy - f * pc.z() * inv - 0.5f;
      const float rp = std::min(max_splat, FromBf16(s.radius) * f * inv);
      int u0 = int(std::ceil(uf - rp)), u1 = int(std::floor(uf + rp));
      int v0 = int(std::ceil(vf - rp)), v1 = int(std::floor(vf + rp));
      if (u0 > u1) u0 = u1 = int(std::lround(uf));
      if (v0 > v1) v0 = v1 = int(std::lround(vf));
      u0 = std::max(u0, 0);
      v0 = std::max(v0, 0);
      u1 = std::min(u1, W - 1);
      v1 = std::min(v1, H - 1);
      const uint32_t id = (bi << kSlotBits) | slot;
      const float sigma = FromBf16(s.sigma);
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) {
          const size_t k = size_t(v) * size_t(W) + size_t(u);
          const float d2 = (float(u) - uf) * (float(u) - uf) + (float(v) - vf) * (float(v) - vf);
          if (index_[k] != kNoSurfel) {
            // Surfels of one surface (depths within their sigmas) share the pixels by nearness
            // to their centres, so none of them starves; otherwise the nearer one wins.
            const float so = zsig_[k];
            const float tol = 2.0f * std::sqrt(sigma * sigma + so * so) + 0.001f;
            if (pc.x() > zbuf_[k] + tol) continue;
            if (pc.x() >= zbuf_[k] - tol && d2 >= dist_[k]) continue;
          }
          zbuf_[k] = pc.x();
          dist_[k] = d2;
          zsig_[k] = sigma;
          index_[k] = id;
        }
    }
  }
}

SurfelFrameStats SurfelMap::InsertFrame(const std::vector<Eigen::Vector3d>& body_points,
                                        const Eigen::Isometry3d& world_from_body,
                                        const CameraIntrinsics& K) {
  SurfelFrameStats st;
  st.received = body_points.size();
  const FusedMapOptions& fo = options_.fused;
  const SensorBelief& sb = fo.sensor;
  const int W = K.width, H = K.height;
  const size_t npix = size_t(W) * size_t(H);
  const double f = K.Focal(), cx = W / 2.0, cy = H / 2.0;

  // 1. The range image: each point back to the pixel whose ray it lies on.
  range_.assign(npix, 0.0f);
  for (const Eigen::Vector3d& p : body_points) {
    if (!p.allFinite() || !(p.x() > 0.0)) {
      ++st.invalid;
      continue;
    }
    const double uf = cx - f * p.y() / p.x() - 0.5, vf = cy - f * p.z() / p.x() - 0.5;
    if (!(uf > -0.5 && uf < W - 0.5 && vf > -0.5 && vf < H - 0.5)) {
      ++st.invalid;
      continue;
    }
    const size_t k = size_t(std::lround(vf)) * size_t(W) + size_t(std::lround(uf));
    const float r = float(p.norm());
    if (range_[k] == 0.0f || r < range_[k]) range_[k] = r;
  }

  // 2. The index map of the surfels in view.
  zbuf_.assign(npix, std::numeric_limits<float>::infinity());
  dist_.assign(npix, 0.0f);
  zsig_.assign(npix, 0.0f);
  index_.assign(npix, kNoSurfel);
  const Eigen::Isometry3d camera_from_world = world_from_body.inverse();
  Splat(camera_from_world, K);

  // 3. Each pixel's measurement.
  const Eigen::Matrix3d R = world_from_body.linear();
  const Eigen::Vector3d t = world_from_body.translation();
  const int s = fo.normal_stride;
  const double cos_incidence = std::cos(fo.max_incidence);
  const double tan_consistent = std::min(std::tan(fo.max_incidence), 3.0);
  const double cos_normal = std::cos(fo.max_normal_angle);
  const double lateral_angle = sb.lateral_px / f;
  const double k_gate = fo.gate_sigmas;
  if (rays_.size() != npix || rays_k_.width != W || rays_k_.height != H || rays_k_.hfov != K.hfov) {
    rays_.resize(npix);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u)
        rays_[size_t(v) * size_t(W) + size_t(u)] =
            Eigen::Vector3d(f, cx - (u + 0.5), cy - (v + 0.5)).normalized().cast<float>();
    rays_k_ = K;
  }
  auto ray_of = [&](int u, int v) -> Eigen::Vector3d {
    return rays_[size_t(v) * size_t(W) + size_t(u)].cast<double>();
  };
  fresh_.clear();
  fresh_index_.Clear();
  fresh_origin_ = t;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const double r0 = range_[size_t(v) * size_t(W) + size_t(u)];
      if (!(r0 > 0.0)) continue;
      const Eigen::Vector3d ray = ray_of(u, v);
      const double depth = r0 * ray.x();
      const double ax = sb.axial_a + sb.axial_b * (depth - sb.axial_c) * (depth - sb.axial_c);
      const double q = sb.quant_coefficient * depth * depth;
      const double base2 = ax * ax + q * q / 12.0 + sb.min_sigma * sb.min_sigma;
      // Neighbours on the same surface: within 3 sigma plus the step a surface tilted up to
      // ~72 deg makes over the stride.
      const double tol = 3.0 * std::sqrt(2.0 * base2) + r0 * s / f * tan_consistent;
      double rn[4];
      const int du[4] = {-s, s, 0, 0}, dv[4] = {0, 0, -s, s};
      bool ok = u >= s && u + s < W && v >= s && v + s < H;
      for (int i = 0; i < 4 && ok; ++i) {
        rn[i] = range_[size_t(v + dv[i]) * size_t(W) + size_t(u + du[i])];
        ok = rn[i] > 0.0 && std::abs(rn[i] - r0) <= tol;
      }
      if (ok) {  // a flying pixel lies off the line through its neighbours
        ok = std::abs(rn[0] + rn[1] - 2.0 * r0) <= tol && std::abs(rn[2] + rn[3] - 2.0 * r0) <= tol;
      }
      if (!ok) {
        ++st.unusable;
        continue;
      }
      const Eigen::Vector3d P = r0 * ray;
      const Eigen::Vector3d dx = rn[1] * ray_of(u + s, v) - rn[0] * ray_of(u - s, v);
      const Eigen::Vector3d dy = rn[3] * ray_of(u, v + s) - rn[2] * ray_of(u, v - s);
      Eigen::Vector3d nb = dx.cross(dy);
      const double nn = nb.norm();
      if (!(nn > 0.0)) {
        ++st.unusable;
        continue;
      }
      nb /= nn;
      if (nb.dot(ray) > 0) nb = -nb;
      const double cos_i = -nb.dot(ray);
      if (cos_i < cos_incidence) {
        ++st.unusable;
        continue;
      }
      // Range sigma along the ray: axial and quantisation on the depth, and the lateral
      // displacement of the ray, which on a surface tilted by theta moves the range by
      // r * dphi * tan(theta).
      const double tan_i = std::sqrt(std::max(0.0, 1.0 - cos_i * cos_i)) / cos_i;
      const double lat = r0 * lateral_angle * tan_i;
      const double sigma_ray2 = base2 + lat * lat;
      // Weight from the sigma along the normal, the error the map is scored by.
      const double w = 1.0 / (sigma_ray2 * cos_i * cos_i);
      const Eigen::Vector3d pw = R * P + t, nw = R * nb, dw = R * ray;
      const double radius = std::clamp(1.5 * r0 / (f * cos_i), 0.6 * size_, size_);

      const uint32_t id = index_[size_t(v) * size_t(W) + size_t(u)];
      if (id != kNoSurfel) {
        const Block& b = blocks_[id >> kSlotBits];
        const Packed& sp = b.s[id & (kMaxSlots - 1)];
        Eigen::Vector3d ps;
        Decode(b, sp, &ps);
        const Eigen::Vector3d ns = DecodeNormal(sp.n).cast<double>();
        const double rs = FromBf16(sp.radius), sigma_s = FromBf16(sp.sigma);
        const double denom = ns.dot(dw);
        const double den = std::max(std::abs(denom), 0.25);
        const double ts = std::abs(denom) >= 0.25 ? ns.dot(ps - t) / denom : (ps - t).dot(dw);
        const double lateral = (t + ts * dw - ps).norm();
        if (lateral <= 1.5 * rs) {
          const double delta = r0 - ts;
          const double gate = k_gate * std::sqrt(sigma_ray2 + (sigma_s / den) * (sigma_s / den));
          if (std::abs(delta) <= gate) {
            if (ns.dot(nw) >= cos_normal) {
              Merge(id, pw, nw, w, radius, r0);
              ++st.merged;
            } else {
              ++st.conflicting;
            }
            continue;
          }
          if (delta > gate && lateral <= rs) {  // seen through
            Touch(id, kViolated);
            ++st.violations;
          }
        }
      }
      // 4. (collected) A new surfel per grid voxel.
      const Eigen::Vector3i key(FastFloor(pw.x() * inv_bin_), FastFloor(pw.y() * inv_bin_),
                                FastFloor(pw.z() * inv_bin_));
      if ((key.array().abs() >= kCellIndexLimit).any()) {
        ++st.invalid;
        continue;
      }
      bool inserted = false;
      const uint32_t fi =
          fresh_index_.FindOrInsert(PackCellKey(key), uint32_t(fresh_.size()), &inserted);
      const Eigen::Vector3f pl = (pw - t).cast<float>();
      if (inserted) {
        fresh_.emplace_back();
        fresh_.back().p0 = pl;
        fresh_.back().radius = float(radius);
        fresh_.back().range = float(r0);
      }
      NewSurfel& ns = fresh_[fi];
      const float wf = float(w);
      ns.sum_wd += wf * (pl - ns.p0);
      ns.sum_wn += wf * nw.cast<float>();
      ns.sum_w += wf;
      ns.radius = std::min(ns.radius, float(radius));
      ns.range = std::min(ns.range, float(r0));
    }
  }
  EndFrame(&st);
  ++frame_;
  return st;
}

void SurfelMap::EndFrame(SurfelFrameStats* st) {
  const uint32_t confirm = uint32_t(options_.fused.confirm_frames);
  // Violated and not merged in the same frame: one confirmation less; unconfirmed: removed.
  for (const uint32_t id : touched_) {
    Block& b = blocks_[id >> kSlotBits];
    Packed& s = b.s[id & (kMaxSlots - 1)];
    if ((s.flags & kViolated) && !(s.flags & kMerged)) {
      if (s.count < confirm) {
        s.flags |= kDead;
        ++b.dead;
      } else {
        if (s.count == confirm) {
          --num_confirmed_;
          ++b.tentative;
          s.first = uint16_t(frame_);  // a new chance of timeout_frames
        }
        --s.count;
        if (s.count == 0) {
          s.flags |= kDead;
          ++b.dead;
        }
      }
    }
    s.flags &= kDead;
  }
  touched_.clear();
  // New surfels.
  for (const NewSurfel& n : fresh_) {
    const Eigen::Vector3d p = fresh_origin_ + (n.p0 + n.sum_wd / n.sum_w).cast<double>();
    const uint32_t bi = BlockOf(p);
    Block& b = blocks_[bi];
    if (b.s.size() >= kMaxSlots) continue;  // a full block (never on a 0.5 m block at r >= 1 mm)
    Packed s{};
    Encode(b, p, &s);
    EncodeNormal(n.sum_wn.cast<double>().normalized(), s.n);
    s.radius = ToBf16(n.radius);
    s.sigma = ToBf16(float(1.0 / std::sqrt(double(n.sum_w))));
    s.first = s.last = uint16_t(frame_);
    s.count = 1;
    s.range = RangeCode(n.range);
    if (b.s.size() == b.s.capacity())  // grow by an eighth: the slack stays small
      b.s.reserve(b.s.size() + std::max<size_t>(8, b.s.size() / 8));
    b.s.push_back(s);
    ++num_surfels_;
    if (confirm <= 1)
      ++num_confirmed_;
    else
      ++b.tentative;
    ++st->created;
  }
  Sweep(st);
}

// Removes the dead surfels and the unconfirmed ones older than timeout_frames.
void SurfelMap::Sweep(SurfelFrameStats* st) {
  const uint32_t confirm = uint32_t(options_.fused.confirm_frames);
  const uint16_t now = uint16_t(frame_);
  const uint16_t timeout = uint16_t(options_.fused.timeout_frames);
  for (Block& b : blocks_) {
    if (b.tentative == 0 && b.dead == 0) continue;
    size_t out = 0;
    for (size_t i = 0; i < b.s.size(); ++i) {
      const Packed& s = b.s[i];
      const bool tentative = s.count < confirm;
      const bool expired = tentative && uint16_t(now - s.first) >= timeout;
      if ((s.flags & kDead) || expired) {
        if (tentative) --b.tentative;  // a dead surfel is tentative (count < confirm) or 0
        --num_surfels_;
        ++st->removed;
        continue;
      }
      b.s[out++] = s;
    }
    b.s.resize(out);
    // Removed surfels give their memory back (a block that held many unconfirmed ones would
    // otherwise keep its peak capacity).
    if (b.s.capacity() > out + out / 4 + 16) b.s.shrink_to_fit();
    b.dead = 0;
  }
}

size_t SurfelMap::Bytes() const {
  size_t bytes =
      sizeof(*this) + block_index_.Bytes() + fresh_index_.Bytes() + 2 * kHeapBlockOverhead;
  bytes += blocks_.capacity() * sizeof(Block) + kHeapBlockOverhead;
  for (const Block& b : blocks_)
    if (b.s.capacity() > 0) bytes += b.s.capacity() * sizeof(Packed) + kHeapBlockOverhead;
  bytes += range_.capacity() * sizeof(float) + zbuf_.capacity() * sizeof(float) +
           dist_.capacity() * sizeof(float) + zsig_.capacity() * sizeof(float) +
           rays_.capacity() * sizeof(Eigen::Vector3f) + index_.capacity() * sizeof(uint32_t) +
           touched_.capacity() * sizeof(uint32_t) + fresh_.capacity() * sizeof(NewSurfel) +
           6 * kHeapBlockOverhead;
  return bytes;
}

std::vector<SurfelValue> SurfelMap::Surfels(bool all) const {
  std::vector<SurfelValue> out;
  out.reserve(all ? num_surfels_ : num_confirmed_);
  const uint32_t confirm = uint32_t(options_.fused.confirm_frames);
  for (const Block& b : blocks_)
    for (const Packed& s : b.s) {
      const bool confirmed = s.count >= confirm;
      if (!all && !confirmed) continue;
      SurfelValue v;
      Decode(b, s, &v.position);
      v.normal = DecodeNormal(s.n).cast<double>();
      v.radius = FromBf16(s.radius);
      v.sigma = FromBf16(s.sigma);
      v.count = s.count;
      v.range = 0.05 * s.range;
      v.confirmed = confirmed;
      out.push_back(v);
    }
  return out;
}

}  // namespace ceilsim
