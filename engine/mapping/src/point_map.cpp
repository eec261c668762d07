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

PointMap::PointMap(PointMapOptions options) : options_(options) {
  options_.Validate("mapping");
  n_ = options_.ResolvedSubdivision();
  voxel_ = options_.cell_size / double(n_);
  inv_voxel_ = 1.0 / voxel_;
  r2_ = options_.threshold * options_.threshold;
  // The voxel range of a query covers [p - reach, p + reach]; the margin keeps a point at
  // exactly r inside it despite the rounding of p - r (coordinates below ~1e5 m).
  reach_ = options_.threshold + 1e-9;
}

void PointMap::Clear() {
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
  const double limit = double(kCellIndexLimit - 1);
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
    nearby_lo_ = {1, 1, 1};  // the cached neighbourhood may now miss this voxel
    nearby_hi_ = {0, 0, 0};
  }
  return index;
}

void PointMap::Gather(const Eigen::Vector3d& p, const Eigen::Vector3i& v) {
  matches_.clear();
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
  const double px = p.x(), py = p.y(), pz = p.z();
  for (const uint32_t vi : nearby_) {
    const std::vector<Record>& pts = voxels_[vi].points;
    const size_t count = pts.size();
    for (size_t s = 0; s < count; ++s) {
      const double dx = pts[s].x - px, dy = pts[s].y - py, dz = pts[s].z - pz;
      if (dx * dx + dy * dy + dz * dz <= r2_) matches_.push_back({vi, uint32_t(s)});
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

InsertOutcome PointMap::Insert(const Eigen::Vector3d& world_point, uint32_t count) {
  assert(count >= 1);
  Eigen::Vector3i v;
  if (!VoxelOf(world_point, &v)) return InsertOutcome::kInvalid;
  Gather(world_point, v);
  if (matches_.empty()) {
    voxels_[VoxelIndex(v)].points.push_back(
        {world_point.x(), world_point.y(), world_point.z(), count, next_seq_++});
    bool inserted = false;
    ++cells_.FindOrInsert(voxels_[voxel_index_.Find(PackCellKey(v))].cell_key, 0, &inserted);
    ++num_points_;
    return InsertOutcome::kNew;
  }

  // Replace the point and all points within r by their average (report, section "map");
  // with remerge, repeat around the average until no point is within r of it.
  const bool weighted = options_.weighted;
  const int home_first[3] = {FloorDiv(v.x(), n_) * n_, FloorDiv(v.y(), n_) * n_,
                             FloorDiv(v.z(), n_) * n_};
  Eigen::Vector3d m = world_point;
  uint64_t total = count;
  uint32_t seq = 0xFFFFFFFFu;
  deltas_.clear();
  Eigen::Vector3i vm = v;
  for (;;) {
    // m_new = (w_m m + sum w_i q_i) / (w_m + sum w_i), summed as offsets from m for accuracy.
    double wsum = weighted ? double(total) : 1.0;
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    for (const Match& mt : matches_) {
      const Record& q = voxels_[mt.voxel].points[mt.slot];
      const double w = weighted ? double(q.count) : 1.0;
      acc += w * Eigen::Vector3d(q.x - m.x(), q.y - m.y(), q.z - m.z());
      wsum += w;
      total += q.count;
      seq = std::min(seq, q.seq);
    }
    m += acc / wsum;
    // Matches of one voxel come in ascending slot order: remove from the back.
    for (auto it = matches_.rbegin(); it != matches_.rend(); ++it) {
      Voxel& vox = voxels_[it->voxel];
      AddCellDelta(vox.cell_key, -1);
      vox.points[it->slot] = vox.points.back();
      vox.points.pop_back();
      --num_points_;
    }
    const bool ok = VoxelOf(m, &vm);  // m lies in the hull of points within r of valid ones
    assert(ok);
    (void)ok;
    if (!options_.merge_across_borders)  // rounding must not carry m out of its cell
      for (int a = 0; a < 3; ++a) vm[a] = std::clamp(vm[a], home_first[a], home_first[a] + n_ - 1);
    if (!options_.remerge) break;
    Gather(m, vm);
    if (matches_.empty()) break;
  }
  Voxel& target = voxels_[VoxelIndex(vm)];
  target.points.push_back({m.x(), m.y(), m.z(), uint32_t(std::min<uint64_t>(total, 0xFFFFFFFFu)), seq});
  AddCellDelta(target.cell_key, +1);
  ++num_points_;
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
  st.received = body_points.size();
  st.critical_distance = CriticalDistance(K, options_.threshold);
  const double dc2 = st.critical_distance * st.critical_distance;
  const Eigen::Matrix3d R = world_from_body.linear();
  const Eigen::Vector3d t = world_from_body.translation();
  auto insert = [&](const Eigen::Vector3d& world, uint32_t count) {
    switch (Insert(world, count)) {
      case InsertOutcome::kNew: ++st.inserted_new; break;
      case InsertOutcome::kMerged: ++st.merged; break;
      case InsertOutcome::kInvalid: ++st.invalid; break;
    }
  };
  near_points_.clear();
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
        near_points_.push_back(p);
        continue;
      }
    }
    insert(R * p + t, 1);
  }
  if (!near_points_.empty()) {
    const AveragedPoints avg = VoxelAverage(near_points_, options_.threshold);
    st.preaveraged = avg.points.size();
    for (size_t i = 0; i < avg.points.size(); ++i) insert(R * avg.points[i] + t, avg.counts[i]);
  }
  return st;
}

size_t PointMap::Bytes() const {
  size_t bytes = sizeof(*this) + voxel_index_.Bytes() + cells_.Bytes() + 2 * kHeapBlockOverhead;
  bytes += voxels_.capacity() * sizeof(Voxel) + kHeapBlockOverhead;
  for (const Voxel& v : voxels_)
    if (v.points.capacity() > 0)
      bytes += v.points.capacity() * sizeof(Record) + kHeapBlockOverhead;
  bytes += matches_.capacity() * sizeof(Match) + deltas_.capacity() * sizeof(CellDelta) +
           nearby_.capacity() * sizeof(uint32_t) + near_points_.capacity() * sizeof(Eigen::Vector3d);
  return bytes;
}

MapStatistics PointMap::Statistics() const {
  MapStatistics s;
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
  for (size_t i = 0; i < all.size(); ++i)
    out[i] = {Eigen::Vector3d(all[i].rec->x, all[i].rec->y, all[i].rec->z), all[i].rec->count};
  return out;
}

PointCloud PointMap::ToCloud() const {
  PointCloud cloud;
  for (const MapPoint& p : Points()) {
    cloud.points.push_back(p.position);
    cloud.counts.push_back(p.count);
  }
  return cloud;
}

}  // namespace ceilsim
