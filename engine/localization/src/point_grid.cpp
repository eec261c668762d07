#include "ceilsim/localization/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

// Cell coordinates are clamped to +-kLimit so that three fit one 64-bit key without aliasing
// (a far point shares the edge cell; searches clamp the same way, so nothing is missed).
constexpr int kLimit = (1 << 20) - 1;

int ClampedFloor(double v) {
  const double f = std::floor(v);
  if (!(f > -kLimit)) return -kLimit;  // also NaN
  if (f > kLimit) return kLimit;
  return int(f);
}

// The distance from q to cell i's slab [i cell, (i + 1) cell) along one axis (0 inside it), less
// a small slack against rounding: never more than the distance to any point stored in the slab.
inline double SlabGap(double q, int i, double cell) {
  constexpr double kSlack = 1e-7;  // m: far above the rounding of p / cell at any map size
  if (i <= -kLimit || i >= kLimit) return 0.0;  // clamped edge cells hold far points too
  const double lo = i * cell - kSlack, hi = (i + 1) * cell + kSlack;
  return q < lo ? lo - q : (q > hi ? q - hi : 0.0);
}

// (squared distance, slot) pairs kept sorted, at most k.
void Offer(std::vector<std::pair<double, uint32_t>>* best, size_t k, double d2, uint32_t slot) {
  const std::pair<double, uint32_t> item(d2, slot);
  if (best->size() == k && !(item < best->back())) return;
  if (best->size() == k) best->pop_back();
  best->insert(std::upper_bound(best->begin(), best->end(), item), item);
}

}  // namespace

PointGrid::PointGrid(double cell) : cell_(cell), inv_(1.0 / cell) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw InputError("point grid: cell " + std::to_string(cell) + " is not a length > 0");
  Clear();
}

size_t PointGrid::Hash(uint64_t key) {
  // SplitMix64's finaliser (Steele, Lea & Flood 2014) spreads the packed fields over all bits.
  uint64_t z = key + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return size_t(z ^ (z >> 31));
}

uint32_t PointGrid::FindBlock(uint64_t key) const {
  for (size_t s = Hash(key) & mask_;; s = (s + 1) & mask_) {
    if (table_[s].first == key) return table_[s].second;
    if (table_[s].first == kEmptyKey) return kNone;
  }
}

uint32_t PointGrid::InsertBlock(const Eigen::Vector3i& b) {
  const uint64_t key = Pack(b);
  if (2 * (blocks_.size() + 1) > table_.size()) {  // grow: keep the table at most half full
    std::vector<std::pair<uint64_t, uint32_t>> old;
    old.swap(table_);
    table_.assign(old.size() * 2, {kEmptyKey, kNone});
    mask_ = table_.size() - 1;
    for (const auto& e : old) {
      if (e.first == kEmptyKey) continue;
      size_t s = Hash(e.first) & mask_;
      while (table_[s].first != kEmptyKey) s = (s + 1) & mask_;
      table_[s] = e;
    }
  }
  size_t s = Hash(key) & mask_;
  for (; table_[s].first != kEmptyKey; s = (s + 1) & mask_)
    if (table_[s].first == key) return table_[s].second;
  table_[s] = {key, uint32_t(blocks_.size())};
  blocks_.emplace_back();
  block_coords_.push_back(b);
  return table_[s].second;
}

Eigen::Vector3i PointGrid::CellOf(const Eigen::Vector3d& p) const {
  return {ClampedFloor(p.x() * inv_), ClampedFloor(p.y() * inv_), ClampedFloor(p.z() * inv_)};
}

uint64_t PointGrid::Pack(const Eigen::Vector3i& c) {
  const uint64_t m = (uint64_t(1) << 21) - 1;
  return ((uint64_t(c.x() + kLimit) & m) << 42) | ((uint64_t(c.y() + kLimit) & m) << 21) |
         (uint64_t(c.z() + kLimit) & m);
}

namespace {
constexpr int kSide = 4;  // cells a block side (1 << PointGrid::kBlockBits)
// The cell's block (floor division by the side) and its index within the block.
inline Eigen::Vector3i BlockOf(const Eigen::Vector3i& c) {
  return {c.x() >> 2, c.y() >> 2, c.z() >> 2};
}
inline uint32_t InBlock(int x, int y, int z) {
  return uint32_t(((x & 3) << 4) | ((y & 3) << 2) | (z & 3));
}
}  // namespace

Eigen::Vector3i PointGrid::CellCoords(uint32_t cell) const {
  static_assert(kBlockBits == 2 && kBlockCells == 64, "BlockOf and InBlock assume 4 cells a side");
  const Eigen::Vector3i& b = block_coords_[cell / kBlockCells];
  const int i = int(cell % kBlockCells);
  return {b.x() * kSide + (i >> 4), b.y() * kSide + ((i >> 2) & 3), b.z() * kSide + (i & 3)};
}

// The cells' spans of a walk over a box: the block is looked up only when the walk leaves it.
class PointGrid::Reader {
 public:
  explicit Reader(const PointGrid& g) : g_(g) {}
  // The points of cell (x, y, z), or an empty range.
  std::pair<const Entry*, const Entry*> Cell(int x, int y, int z) {
    const uint64_t key = Pack({x >> 2, y >> 2, z >> 2});
    if (key != key_) {
      key_ = key;
      const uint32_t b = g_.FindBlock(key);
      block_ = b == kNone ? nullptr : &g_.blocks_[b];
    }
    if (!block_) return {nullptr, nullptr};
    const Span& s = block_->cells[InBlock(x, y, z)];
    const Entry* first = g_.pool_.data() + s.begin;
    return {first, first + s.count};
  }

 private:
  const PointGrid& g_;
  uint64_t key_ = kEmptyKey;
  const Block* block_ = nullptr;
};

bool PointGrid::Contains(uint32_t slot) const {
  return slot < where_.size() && where_[slot].cell != kNone;
}

void PointGrid::Grow(Span* span) {
  const uint32_t capacity = span->capacity == 0 ? 4 : 2 * span->capacity;
  size_t cls = 0;
  while ((uint32_t(4) << cls) < capacity) ++cls;
  if (free_.size() <= cls) free_.resize(cls + 1);
  uint32_t begin;
  if (!free_[cls].empty()) {
    begin = free_[cls].back();
    free_[cls].pop_back();
  } else {
    begin = uint32_t(pool_.size());
    pool_.resize(pool_.size() + capacity);
  }
  std::copy(pool_.begin() + span->begin, pool_.begin() + span->begin + span->count,
            pool_.begin() + begin);
  if (span->capacity > 0) free_[cls - 1].push_back(span->begin);
  span->begin = begin;
  span->capacity = capacity;
}

void PointGrid::Set(uint32_t slot, const Eigen::Vector3d& p) {
  if (slot >= where_.size()) where_.resize(size_t(slot) + 1);
  const Eigen::Vector3i c = CellOf(p);
  Where& w = where_[slot];
  if (w.cell != kNone && CellCoords(w.cell) == c) {
    pool_[SpanOf(w.cell).begin + w.index].p = p;  // moved within its cell
    return;
  }
  Remove(slot);
  const uint32_t block = InsertBlock(BlockOf(c));
  if (!bounded_) {
    lo_ = hi_ = c;
    bounded_ = true;
  }
  lo_ = lo_.cwiseMin(c);
  hi_ = hi_.cwiseMax(c);
  const uint32_t cell = block * kBlockCells + InBlock(c.x(), c.y(), c.z());
  Span& span = SpanOf(cell);
  if (span.count == span.capacity) Grow(&span);
  w.cell = cell;
  w.index = span.count;
  pool_[span.begin + span.count] = {p, slot};
  ++span.count;
  ++size_;
}

void PointGrid::Remove(uint32_t slot) {
  if (!Contains(slot)) return;
  Where& w = where_[slot];
  Span& span = SpanOf(w.cell);
  const uint32_t last = span.count - 1;
  if (w.index != last) {  // the cell's last point takes the freed place
    Entry& e = pool_[span.begin + w.index];
    e = pool_[span.begin + last];
    where_[e.slot].index = w.index;
  }
  --span.count;
  w.cell = kNone;
  --size_;
}

void PointGrid::Clear() {
  table_.assign(64, {kEmptyKey, kNone});
  mask_ = table_.size() - 1;
  blocks_.clear();
  block_coords_.clear();
  pool_.clear();
  free_.clear();
  where_.clear();
  size_ = 0;
  bounded_ = false;
  lo_ = hi_ = Eigen::Vector3i::Zero();
}

int64_t PointGrid::Nearest(const Eigen::Vector3d& query, double max_distance,
                           double* squared_distance) const {
  if (size_ == 0 || !(max_distance > 0.0)) return -1;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(max_distance);
  const Eigen::Vector3i a = CellOf(query - r).cwiseMax(lo_), b = CellOf(query + r).cwiseMin(hi_);
  double best = max_distance * max_distance;
  int64_t found = -1;
  Reader reader(*this);
  auto scan = [&](int x, int y, int z) {
    const auto [first, last] = reader.Cell(x, y, z);
    for (const Entry* e = first; e != last; ++e) {
      const double d2 = (e->p - query).squaredNorm();
      if (d2 < best || (d2 == best && found >= 0 && e->slot < uint32_t(found))) {
        best = d2;
        found = e->slot;
      }
    }
  };
  // The query's own cell first (it usually holds the answer), then every other cell of the
  // box whose nearest face is not farther than the best so far. The result is the smallest
  // (distance, slot) over all points in the ball whatever the order, so skipping a cell that
  // cannot hold a point at <= best changes nothing. Cell bounds are widened by kSlack against
  // rounding in CellOf; clamped edge cells (far points) are never skipped.
  const Eigen::Vector3i home = CellOf(query);
  const bool home_in = (home.array() >= a.array()).all() && (home.array() <= b.array()).all();
  if (home_in) scan(home.x(), home.y(), home.z());
  auto gap = [&](int i, int axis) { return SlabGap(query(axis), i, cell_); };
  for (int x = a.x(); x <= b.x(); ++x) {
    const double gx = gap(x, 0), gx2 = gx * gx;
    if (gx2 > best) continue;
    for (int y = a.y(); y <= b.y(); ++y) {
      const double gy = gap(y, 1), gxy2 = gx2 + gy * gy;
      if (gxy2 > best) continue;
      for (int z = a.z(); z <= b.z(); ++z) {
        if (home_in && x == home.x() && y == home.y() && z == home.z()) continue;
        const double gz = gap(z, 2);
        if (gxy2 + gz * gz > best) continue;
        scan(x, y, z);
      }
    }
  }
  if (found >= 0 && squared_distance) *squared_distance = best;
  return found;
}

void PointGrid::KNearest(const Eigen::Vector3d& query, int k, std::vector<uint32_t>* slots) const {
  slots->clear();
  if (size_ == 0 || k <= 0) return;
  const size_t want = std::min(size_t(k), size_);
  const Eigen::Vector3i c = CellOf(query);
  {
    // Fast path: the points of the 3 x 3 x 3 cells around the query's that lie nearer than
    // `cover` (everything within cover of the query lies in that block), the `want` smallest
    // (squared distance, slot) of them selected at once. When there are at least `want` of them
    // (or the block holds every occupied cell), no point outside can enter: the same k nearest,
    // in the same order, as the shells below, which offer point by point into a sorted list.
    double cover = kLimit * cell_;
    for (int axis = 0; axis < 3; ++axis) {
      cover = std::min(cover, query(axis) - (c(axis) - 1) * cell_);
      cover = std::min(cover, (c(axis) + 2) * cell_ - query(axis));
    }
    const bool whole = (c.array() - 1 <= lo_.array()).all() && (c.array() + 1 >= hi_.array()).all();
    const double limit = whole ? std::numeric_limits<double>::infinity() : cover * cover;
    // A tighter first radius: this thread's last fast-path k-th squared distance, widened by
    // kGuessMargin (queries come grouped by cell, so the density is alike). When at least
    // `want` points lie within it, they are the k nearest (every point within it lies in the
    // block, as guess < limit); otherwise the block is read again up to `limit`. Only the
    // work depends on the guess, never the answer.
    constexpr double kGuessMargin = 1.5;
    thread_local double guess = 0.0;
    thread_local std::vector<std::pair<double, uint32_t>> near_buffer;
    std::vector<std::pair<double, uint32_t>>& near = near_buffer;
    const Eigen::Vector3i a = (c.array() - 1).matrix().cwiseMax(lo_),
                          b = (c.array() + 1).matrix().cwiseMin(hi_);
    auto collect = [&](double bound) {
      near.clear();
      Reader reader(*this);
      for (int x = a.x(); x <= b.x(); ++x) {
        const double gx = SlabGap(query.x(), x, cell_), gx2 = gx * gx;
        if (!(gx2 < bound)) continue;
        for (int y = a.y(); y <= b.y(); ++y) {
          const double gy = SlabGap(query.y(), y, cell_), gxy2 = gx2 + gy * gy;
          if (!(gxy2 < bound)) continue;
          for (int z = a.z(); z <= b.z(); ++z) {
            const double gz = SlabGap(query.z(), z, cell_);
            if (!(gxy2 + gz * gz < bound)) continue;  // the cell lies wholly beyond the bound
            const auto [first, last] = reader.Cell(x, y, z);
            for (const Entry* e = first; e != last; ++e) {
              const double d2 = (e->p - query).squaredNorm();
              if (d2 < bound) near.emplace_back(d2, e->slot);
            }
          }
        }
      }
    };
    const double guessed = guess;
    bool done = false;
    if (guessed > 0.0 && guessed < limit) {
      collect(guessed);
      done = near.size() >= want;
    }
    if (!done) {
      collect(limit);
      done = near.size() >= want || whole;
    }
    if (done) {
      const size_t n = std::min(want, near.size());
      if (n < near.size()) std::nth_element(near.begin(), near.begin() + long(n), near.end());
      std::sort(near.begin(), near.begin() + long(n));
      if (n == want) guess = kGuessMargin * near[n - 1].first;
      slots->reserve(n);
      for (size_t i = 0; i < n; ++i) slots->push_back(near[i].second);
      return;
    }
  }
  std::vector<std::pair<double, uint32_t>> best;
  best.reserve(want + 1);
  auto gap = [&](int i, int axis) { return SlabGap(query(axis), i, cell_); };
  Reader reader(*this);
  auto visit = [&](int x, int y, int z) {
    // A full list rejects every point not nearer than its last: a cell wholly beyond that
    // cannot change it (exact, as in Nearest).
    if (best.size() == want) {
      const double gx = gap(x, 0), gy = gap(y, 1), gz = gap(z, 2);
      if (gx * gx + gy * gy + gz * gz > best.back().first) return;
    }
    const auto [first, last] = reader.Cell(x, y, z);
    for (const Entry* e = first; e != last; ++e)
      Offer(&best, want, (e->p - query).squaredNorm(), e->slot);
  };
  for (int R = 0;; ++R) {
    // The shell of cells at Chebyshev distance R from the query's cell, within the bounds.
    for (int x = std::max(c.x() - R, lo_.x()); x <= std::min(c.x() + R, hi_.x()); ++x)
      for (int y = std::max(c.y() - R, lo_.y()); y <= std::min(c.y() + R, hi_.y()); ++y) {
        const bool side = std::abs(x - c.x()) == R || std::abs(y - c.y()) == R;
        if (side) {
          for (int z = std::max(c.z() - R, lo_.z()); z <= std::min(c.z() + R, hi_.z()); ++z)
            visit(x, y, z);
        } else {
          if (c.z() - R >= lo_.z() && c.z() - R <= hi_.z()) visit(x, y, c.z() - R);
          if (R > 0 && c.z() + R >= lo_.z() && c.z() + R <= hi_.z()) visit(x, y, c.z() + R);
        }
      }
    // Everything within `cover` of the query lies in the block read so far.
    double cover = kLimit * cell_;
    for (int a = 0; a < 3; ++a) {
      cover = std::min(cover, query(a) - (c(a) - R) * cell_);
      cover = std::min(cover, (c(a) + R + 1) * cell_ - query(a));
    }
    const bool all = (c.array() - R <= lo_.array()).all() && (c.array() + R >= hi_.array()).all();
    if (all || (best.size() == want && best.back().first < cover * cover)) break;
  }
  slots->reserve(best.size());
  for (const auto& b : best) slots->push_back(b.second);
}

}  // namespace ceilsim::localization
