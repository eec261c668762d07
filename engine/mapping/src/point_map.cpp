#include "ceilsim/mapping/point_map.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "ceilsim/mapping/critical_distance.h"
#include "ceilsim/mapping/voxel_average.h"

namespace ceilsim {

namespace {

// floor for |x| < 2^31 without a libm call.
inline int FastFloor(double x) {
  const int i = int(x);
  return i - int(x < double(i));
}

inline int FloorDiv(int a, int n) { return a >= 0 ? a / n : -((-a + n - 1) / n); }

constexpr size_t kHeapBlockOverhead = 16;  // glibc malloc: 8-byte header, 16-byte granules

}  // namespace

PointMap::PointMap(PointMapOptions options)
    : options_(options),
      near_((options.Validate("mapping"), options.threshold)),
      surfels_(options) {
  n_ = options_.ResolvedSubdivision();
  voxel_ = options_.cell_size / double(n_);
  inv_voxel_ = 1.0 / voxel_;
  r2_ = options_.threshold * options_.threshold;
  // A query collects the points within 2r of the new point: with the merged point m within r
  // of it, every point within r of m is among them. The margin keeps a point at exactly 2r
  // inside the voxel range despite the rounding of p - 2r (coordinates below ~1e5 m).
  reach_ = 2.0 * options_.threshold + 1e-9;
}

void PointMap::Clear() {
  surfels_.Clear();
  voxel_index_.Clear();
  voxels_.clear();
  cells_.Clear();
  num_points_ = 0;
  next_seq_ = 0;
  nearby_.clear();
  nearby_lo_ = {1, 1, 1};
  nearby_hi_ = {0, 0, 0};
}

bool PointMap::VoxelOf(const Eigen::Vector3d& p, Eigen::Vector3i* v) const {
  const Eigen::Vector3d q = p * inv_voxel_;
  const double limit = double(kCellIndexLimit - 3);
  if (!(std::abs(q.x()) < limit && std::abs(q.y()) < limit && std::abs(q.z()) < limit))
    return false;  // also rejects NaN
  *v = {FastFloor(q.x()), FastFloor(q.y()), FastFloor(q.z())};
  return true;
}

uint64_t PointMap::CellKeyOfVoxel(const Eigen::Vector3i& v) const {
  return PackCellKey({FloorDiv(v.x(), n_), FloorDiv(v.y(), n_), FloorDiv(v.z(), n_)});
}

uint32_t PointMap::VoxelIndex(const Eigen::Vector3i& v) {
  bool inserted = false;
  const uint64_t key = PackCellKey(v);
  const uint32_t index = voxel_index_.FindOrInsert(key, uint32_t(voxels_.size()), &inserted);
  if (inserted) {
    voxels_.push_back(Voxel{key, CellKeyOfVoxel(v), {}});
    // Keep the cached neighbourhood complete.
    if ((v.array() >= nearby_lo_.array()).all() && (v.array() <= nearby_hi_.array()).all())
      nearby_.push_back(index);
  }
  return index;
}

void PointMap::Gather(const Eigen::Vector3d& p, const Eigen::Vector3i& v) {
  cand_.clear();
  // The voxels meeting [p - 2r, p + 2r]: with the voxel side >= 4r at most 2 per axis.
  // Consecutive pixels mostly share this range, so its voxel list is cached.
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = FastFloor((p[a] - reach_) * inv_voxel_);
    hi[a] = FastFloor((p[a] + reach_) * inv_voxel_);
    if (!options_.merge_across_borders) {  // only the voxels of v's own cell
      const int first = FloorDiv(v[a], n_) * n_;
      lo[a] = std::max(lo[a], first);
      hi[a] = std::min(hi[a], first + n_ - 1);
    }
  }
  if (lo != nearby_lo_ || hi != nearby_hi_) {
    nearby_.clear();
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const uint32_t index = voxel_index_.Find(PackCellKey({i, j, k}));
          if (index != CellHashTable::kNone) nearby_.push_back(index);
        }
    nearby_lo_ = lo;
    nearby_hi_ = hi;
  }
  const double px = p.x(), py = p.y(), pz = p.z(), four_r2 = 4.0 * r2_;
  for (const uint32_t vi : nearby_) {
    const std::vector<Record>& pts = voxels_[vi].points;
    const size_t count = pts.size();
    for (size_t s = 0; s < count; ++s) {
      const double dx = pts[s].x - px, dy = pts[s].y - py, dz = pts[s].z - pz;
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 <= four_r2) cand_.push_back({vi, uint32_t(s), d2, false});
    }
  }
}

void PointMap::AddCellDelta(uint64_t cell_key, int delta) {
  for (CellDelta& d : deltas_)
    if (d.cell_key == cell_key) {
      d.delta += delta;
      return;
    }
  deltas_.push_back({cell_key, delta});
}

// Merges every unused candidate within r of `center` into m: m_new = (w_m m + sum w_i q_i) /
// (w_m + sum w_i), w = counts when weighted, else 1 (the report's plain average). Summed as
// offsets from m for accuracy. Returns through m; leaves m untouched when nothing is in range.
void PointMap::MergeRound(Eigen::Vector3d* m, uint64_t* total, uint32_t* seq,
                          const Eigen::Vector3d& center) {
  const bool weighted = options_.weighted;
  double wsum = weighted ? double(*total) : 1.0;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (Candidate& c : cand_) {
    if (c.used) continue;
    const Record& q = voxels_[c.voxel].points[c.slot];
    const Eigen::Vector3d d(q.x - center.x(), q.y - center.y(), q.z - center.z());
    if (d.squaredNorm() > r2_) continue;
    c.used = true;
    const double w = weighted ? double(q.count) : 1.0;
    acc += w * Eigen::Vector3d(q.x - m->x(), q.y - m->y(), q.z - m->z());
    wsum += w;
    *total += q.count;
    *seq = std::min(*seq, q.seq);
  }
  *m += acc / wsum;
}

// Swap-removes the used candidates (in reverse order, so slots of one voxel fall from the back)
// except cand_[keep], whose slot is updated if a removal moves it.
void PointMap::RemoveUsed(int keep) {
  for (int i = int(cand_.size()) - 1; i >= 0; --i) {
    const Candidate& c = cand_[size_t(i)];
    if (!c.used || i == keep) continue;
    Voxel& vox = voxels_[c.voxel];
    if (keep >= 0 && cand_[size_t(keep)].voxel == c.voxel &&
        cand_[size_t(keep)].slot == vox.points.size() - 1)
      cand_[size_t(keep)].slot = c.slot;
    vox.points[c.slot] = vox.points.back();
    vox.points.pop_back();
    AddCellDelta(vox.cell_key, -1);
    --num_points_;
  }
}

InsertOutcome PointMap::Insert(const Eigen::Vector3d& world_point, uint32_t count) {
  assert(count >= 1);
  assert(!fused());
  Eigen::Vector3i v;
  if (!VoxelOf(world_point, &v)) return InsertOutcome::kInvalid;
  Gather(world_point, v);
  bool any = false;
  for (const Candidate& c : cand_) any |= c.d2 <= r2_;
  if (!any) {
    voxels_[VoxelIndex(v)].points.push_back(
        {world_point.x(), world_point.y(), world_point.z(), count, next_seq_++});
    ++cells_.FindOrInsert(CellKeyOfVoxel(v), 0, nullptr);
    ++num_points_;
    return InsertOutcome::kNew;
  }

  // Replace the point and all points within r by their average (report, "the map"); with
  // remerge, repeat around the average until no point is within r of it.
  const int home_first[3] = {FloorDiv(v.x(), n_) * n_, FloorDiv(v.y(), n_) * n_,
                             FloorDiv(v.z(), n_) * n_};
  auto voxel_of_merged = [&](const Eigen::Vector3d& m) {
    Eigen::Vector3i vm;
    const bool ok = VoxelOf(m, &vm);  // m lies in the hull of valid points
    assert(ok);
    (void)ok;
    if (!options_.merge_across_borders)  // rounding must not carry m out of its cell
      for (int a = 0; a < 3; ++a) vm[a] = std::clamp(vm[a], home_first[a], home_first[a] + n_ - 1);
    return vm;
  };
  Eigen::Vector3d m = world_point;
  uint64_t total = count;
  uint32_t seq = 0xFFFFFFFFu;
  deltas_.clear();
  MergeRound(&m, &total, &seq, world_point);
  bool beyond = false;  // m moved more than r from the new point: candidates may not cover
  while (options_.remerge) {
    if ((m - world_point).squaredNorm() > r2_) {
      beyond = true;
      break;
    }
    const Eigen::Vector3d before = m;
    const uint64_t total_before = total;
    MergeRound(&m, &total, &seq, before);
    if (total == total_before) break;
  }
  Eigen::Vector3i vm = voxel_of_merged(m);
  int keep = -1;  // overwrite a merged record in m's voxel instead of removing and re-adding
  if (!beyond) {
    const uint64_t key = PackCellKey(vm);
    for (size_t i = 0; i < cand_.size() && keep < 0; ++i)
      if (cand_[i].used && voxels_[cand_[i].voxel].key == key) keep = int(i);
  }
  RemoveUsed(keep);
  while (beyond) {  // rare: continue with fresh queries around m
    Gather(m, vm);
    const uint64_t total_before = total;
    const Eigen::Vector3d center = m;
    MergeRound(&m, &total, &seq, center);
    if (total == total_before) break;
    RemoveUsed(-1);
    vm = voxel_of_merged(m);
  }
  const Record rec{m.x(), m.y(), m.z(), uint32_t(std::min<uint64_t>(total, 0xFFFFFFFFu)), seq};
  if (keep >= 0) {
    voxels_[cand_[size_t(keep)].voxel].points[cand_[size_t(keep)].slot] = rec;
  } else {
    Voxel& target = voxels_[VoxelIndex(vm)];
    target.points.push_back(rec);
    AddCellDelta(target.cell_key, +1);
    ++num_points_;
  }
  for (const CellDelta& d : deltas_) {
    if (d.delta == 0) continue;
    uint32_t& n = cells_.FindOrInsert(d.cell_key, 0, nullptr);
    n = uint32_t(int64_t(n) + d.delta);
    if (n == 0) cells_.Erase(d.cell_key);
  }
  return InsertOutcome::kMerged;
}

InsertStats PointMap::InsertFrame(const std::vector<Eigen::Vector3d>& body_points,
                                  const Eigen::Isometry3d& world_from_body,
                                  const CameraIntrinsics& K) {
  K.Validate("mapping: InsertFrame intrinsics");
  InsertStats st;
  if (fused()) {
    const SurfelFrameStats f = surfels_.InsertFrame(body_points, world_from_body, K);
    st.received = f.received;
    st.invalid = f.invalid;
    st.merged = f.merged;
    st.inserted_new = f.created;
    st.unusable = f.unusable;
    st.conflicting = f.conflicting;
    st.violations = f.violations;
    st.removed = f.removed;
    return st;
  }
  st.received = body_points.size();
  st.critical_distance = CriticalDistance(K, options_.threshold);
  const double dc2 = st.critical_distance * st.critical_distance;
  const Eigen::Matrix3d R = world_from_body.linear();
  const Eigen::Vector3d t = world_from_body.translation();
  auto insert = [&](const Eigen::Vector3d& world, uint32_t count) {
    switch (Insert(world, count)) {
      case InsertOutcome::kNew:
        ++st.inserted_new;
        break;
      case InsertOutcome::kMerged:
        ++st.merged;
        break;
      case InsertOutcome::kInvalid:
        ++st.invalid;
        break;
    }
  };
  near_.Clear();
  for (const Eigen::Vector3d& p : body_points) {
    if (!p.allFinite()) {
      ++st.invalid;
      continue;
    }
    if (p.squaredNorm() < dc2) {
      ++st.near;
      if (options_.near_filter == NearFilter::kDrop) {
        ++st.dropped;
        continue;
      }
      if (options_.near_filter == NearFilter::kPreaverage) {
        near_.Add(p);
        continue;
      }
    }
    insert(R * p + t, 1);
  }
  if (options_.near_filter == NearFilter::kPreaverage && st.near > 0) {
    const AveragedPoints avg = near_.Result();
    st.preaveraged = avg.points.size();
    for (size_t i = 0; i < avg.points.size(); ++i) insert(R * avg.points[i] + t, avg.counts[i]);
  }
  return st;
}

size_t PointMap::NumCells() const {
  if (!fused()) return cells_.size();
  return Statistics().cells;
}

size_t PointMap::Bytes() const {
  if (fused()) return sizeof(*this) - sizeof(SurfelMap) + surfels_.Bytes();
  size_t bytes = sizeof(*this) + voxel_index_.Bytes() + cells_.Bytes() + 2 * kHeapBlockOverhead;
  bytes += voxels_.capacity() * sizeof(Voxel) + kHeapBlockOverhead;
  for (const Voxel& v : voxels_)
    if (v.points.capacity() > 0) bytes += v.points.capacity() * sizeof(Record) + kHeapBlockOverhead;
  bytes += cand_.capacity() * sizeof(Candidate) + deltas_.capacity() * sizeof(CellDelta) +
           nearby_.capacity() * sizeof(uint32_t) + near_.Bytes() + 4 * kHeapBlockOverhead;
  return bytes;
}

MapStatistics PointMap::Statistics() const {
  MapStatistics s;
  if (fused()) {  // the cell grid of the confirmed surfels, counted when asked
    s.points = surfels_.NumConfirmed();
    s.voxels = surfels_.NumBlocks();
    s.bytes = Bytes();
    s.scratch_bytes = surfels_.ScratchBytes();
    s.unconfirmed = surfels_.NumSurfels() - surfels_.NumConfirmed();
    CellHashTable cells;
    const double inv = 1.0 / options_.cell_size;
    for (const SurfelValue& v : surfels_.Surfels()) {
      const Eigen::Vector3d q = v.position * inv;
      ++cells.FindOrInsert(PackCellKey({FastFloor(q.x()), FastFloor(q.y()), FastFloor(q.z())}), 0,
                           nullptr);
    }
    s.cells = cells.size();
    for (const CellHashTable::Entry& e : cells.slots()) {
      if (e.key == CellHashTable::kEmpty) continue;
      if (s.points_per_cell.size() <= e.value) s.points_per_cell.resize(size_t(e.value) + 1, 0);
      ++s.points_per_cell[e.value];
    }
    return s;
  }
  s.points = num_points_;
  s.cells = cells_.size();
  s.voxels = voxels_.size();
  s.bytes = Bytes();
  for (const CellHashTable::Entry& e : cells_.slots()) {
    if (e.key == CellHashTable::kEmpty) continue;
    if (s.points_per_cell.size() <= e.value) s.points_per_cell.resize(size_t(e.value) + 1, 0);
    ++s.points_per_cell[e.value];
  }
  return s;
}

std::vector<MapPoint> PointMap::Points() const {
  if (fused()) {
    const std::vector<SurfelValue> sv = surfels_.Surfels();
    std::vector<MapPoint> out(sv.size());
    for (size_t i = 0; i < sv.size(); ++i)
      out[i] = {sv[i].position, sv[i].count, sv[i].normal, sv[i].radius, sv[i].sigma, sv[i].range};
    return out;
  }
  struct Keyed {
    uint64_t cell;
    uint32_t seq;
    const Record* rec;
  };
  std::vector<Keyed> all;
  all.reserve(num_points_);
  for (const Voxel& v : voxels_)
    for (const Record& r : v.points) all.push_back({v.cell_key, r.seq, &r});
  std::sort(all.begin(), all.end(), [](const Keyed& a, const Keyed& b) {
    return a.cell != b.cell ? a.cell < b.cell : a.seq < b.seq;
  });
  std::vector<MapPoint> out(all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    out[i].position = Eigen::Vector3d(all[i].rec->x, all[i].rec->y, all[i].rec->z);
    out[i].count = all[i].rec->count;
  }
  return out;
}

PointCloud PointMap::ToCloud() const {
  PointCloud cloud;
  if (fused()) {
    for (const SurfelValue& v : surfels_.Surfels()) {
      cloud.points.push_back(v.position);
      cloud.normals.push_back(v.normal);
      cloud.radii.push_back(float(v.radius));
      cloud.confidences.push_back(float(v.count));
      cloud.sigmas.push_back(float(v.sigma));
    }
    return cloud;
  }
  for (const MapPoint& p : Points()) {
    cloud.points.push_back(p.position);
    cloud.counts.push_back(p.count);
  }
  return cloud;
}

}  // namespace ceilsim
