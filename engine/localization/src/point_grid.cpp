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

uint32_t PointGrid::FindIndex(uint64_t key) const {
  for (size_t s = Hash(key) & mask_;; s = (s + 1) & mask_) {
    if (table_[s].first == key) return table_[s].second;
    if (table_[s].first == kEmptyKey) return kNone;
  }
}

uint32_t PointGrid::Insert(const Eigen::Vector3i& c) {
  const uint64_t key = Pack(c);
  if (2 * (cells_.size() + 1) > table_.size()) {  // grow: keep the table at most half full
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
  table_[s] = {key, uint32_t(cells_.size())};
  cells_.emplace_back();
  cell_coords_.push_back(c);
  if (cells_.size() == 1 && size_ == 0) lo_ = hi_ = c;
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

const PointGrid::Cell* PointGrid::Find(const Eigen::Vector3i& c) const {
  const uint32_t i = FindIndex(Pack(c));
  return i == kNone ? nullptr : &cells_[i];
}

bool PointGrid::Contains(uint32_t slot) const {
  return slot < where_.size() && where_[slot].cell != kNone;
}

void PointGrid::Set(uint32_t slot, const Eigen::Vector3d& p) {
  if (slot >= where_.size()) where_.resize(size_t(slot) + 1);
  const Eigen::Vector3i c = CellOf(p);
  Where& w = where_[slot];
  if (w.cell != kNone && cell_coords_[w.cell] == c) {
    cells_[w.cell].points[w.index] = p;  // moved within its cell
    return;
  }
  Remove(slot);
  const uint32_t index = Insert(c);
  lo_ = lo_.cwiseMin(c);
  hi_ = hi_.cwiseMax(c);
  Cell& cell = cells_[index];
  w.cell = index;
  w.index = uint32_t(cell.points.size());
  cell.points.push_back(p);
  cell.slots.push_back(slot);
  ++size_;
}

void PointGrid::Remove(uint32_t slot) {
  if (!Contains(slot)) return;
  Where& w = where_[slot];
  Cell& cell = cells_[w.cell];
  const uint32_t last = uint32_t(cell.points.size() - 1);
  if (w.index != last) {  // the cell's last point takes the freed place
    cell.points[w.index] = cell.points[last];
    cell.slots[w.index] = cell.slots[last];
    where_[cell.slots[w.index]].index = w.index;
  }
  cell.points.pop_back();
  cell.slots.pop_back();
  w.cell = kNone;
  --size_;
}

void PointGrid::Clear() {
  table_.assign(64, {kEmptyKey, kNone});
  mask_ = table_.size() - 1;
  cells_.clear();
  cell_coords_.clear();
  where_.clear();
  size_ = 0;
  lo_ = hi_ = Eigen::Vector3i::Zero();
}

int64_t PointGrid::Nearest(const Eigen::Vector3d& query, double max_distance,
                           double* squared_distance) const {
  if (size_ == 0 || !(max_distance > 0.0)) return -1;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(max_distance);
  const Eigen::Vector3i a = CellOf(query - r).cwiseMax(lo_), b = CellOf(query + r).cwiseMin(hi_);
  double best = max_distance * max_distance;
  int64_t found = -1;
  auto scan = [&](const Cell& c) {
    for (size_t i = 0; i < c.points.size(); ++i) {
      const double d2 = (c.points[i] - query).squaredNorm();
      if (d2 < best || (d2 == best && found >= 0 && c.slots[i] < uint32_t(found))) {
        best = d2;
        found = c.slots[i];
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
  if (home_in)
    if (const Cell* c = Find(home)) scan(*c);
  constexpr double kSlack = 1e-7;  // m: far above the rounding of p / cell at any map size
  auto gap = [&](int i, int axis) {
    if (i <= -kLimit || i >= kLimit) return 0.0;
    const double lo = i * cell_ - kSlack, hi = (i + 1) * cell_ + kSlack, q = query(axis);
    return q < lo ? lo - q : (q > hi ? q - hi : 0.0);
  };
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
        if (const Cell* c = Find({x, y, z})) scan(*c);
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
    thread_local std::vector<std::pair<double, uint32_t>> near;
    near.clear();
    const Eigen::Vector3i a = (c.array() - 1).matrix().cwiseMax(lo_),
                          b = (c.array() + 1).matrix().cwiseMin(hi_);
    for (int x = a.x(); x <= b.x(); ++x)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int z = a.z(); z <= b.z(); ++z)
          if (const Cell* cell = Find({x, y, z}))
            for (size_t i = 0; i < cell->points.size(); ++i) {
              const double d2 = (cell->points[i] - query).squaredNorm();
              if (d2 < limit) near.emplace_back(d2, cell->slots[i]);
            }
    if (near.size() >= want || whole) {
      const size_t n = std::min(want, near.size());
      if (n < near.size()) std::nth_element(near.begin(), near.begin() + long(n), near.end());
      std::sort(near.begin(), near.begin() + long(n));
      slots->reserve(n);
      for (size_t i = 0; i < n; ++i) slots->push_back(near[i].second);
      return;
    }
  }
  std::vector<std::pair<double, uint32_t>> best;
  best.reserve(want + 1);
  constexpr double kSlack = 1e-7;  // m, as in Nearest
  auto gap = [&](int i, int axis) {
    if (i <= -kLimit || i >= kLimit) return 0.0;
    const double lo = i * cell_ - kSlack, hi = (i + 1) * cell_ + kSlack, q = query(axis);
    return q < lo ? lo - q : (q > hi ? q - hi : 0.0);
  };
  auto visit = [&](int x, int y, int z) {
    // A full list rejects every point not nearer than its last: a cell wholly beyond that
    // cannot change it (exact, as in Nearest).
    if (best.size() == want) {
      const double gx = gap(x, 0), gy = gap(y, 1), gz = gap(z, 2);
      if (gx * gx + gy * gy + gz * gz > best.back().first) return;
    }
    const Cell* cell = Find({x, y, z});
    if (!cell) return;
    for (size_t i = 0; i < cell->points.size(); ++i)
      Offer(&best, want, (cell->points[i] - query).squaredNorm(), cell->slots[i]);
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
