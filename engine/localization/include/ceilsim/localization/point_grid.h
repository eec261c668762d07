#pragma once
// A hash grid of points for exact neighbour search in a cloud that changes point by point:
// cubic cells of side `cell`, each holding the points that lie in it (KISS-ICP's
// VoxelHashMap, Vizzo et al. 2023, with points addressed by a slot so they can move). Insert,
// move and remove cost O(1); a search reads only the cells a query's ball overlaps.
#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace ceilsim::localization {

class PointGrid {
 public:
  // cell > 0 and finite (throws InputError otherwise).
  explicit PointGrid(double cell = 0.1);

  // Puts point `slot` at p: adds it when absent, moves it otherwise. Slots are small integers
  // (the grid keeps one entry per slot up to the largest). p must be finite.
  void Set(uint32_t slot, const Eigen::Vector3d& p);
  void Remove(uint32_t slot);  // no-op when absent
  void Clear();
  bool Contains(uint32_t slot) const;
  size_t size() const { return size_; }
  double cell() const { return cell_; }

  // The slot of the nearest point strictly closer than max_distance, or -1, and its squared
  // distance; ties go to the smaller slot. Exact: every cell the ball overlaps is read.
  int64_t Nearest(const Eigen::Vector3d& query, double max_distance,
                  double* squared_distance) const;
  // The k nearest points' slots (all of them when fewer), nearest first, ties by slot. Exact:
  // shells of cells are read until the k-th distance is inside what they cover.
  void KNearest(const Eigen::Vector3d& query, int k, std::vector<uint32_t>* slots) const;

 private:
  struct Cell {
    std::vector<Eigen::Vector3d> points;
    std::vector<uint32_t> slots;
  };
  struct Where {
    uint32_t cell = kNone;
    uint32_t index = 0;
  };
  static constexpr uint32_t kNone = 0xffffffffu;
  static constexpr uint64_t kEmptyKey = ~uint64_t(0);  // no packed key has all bits set
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;
  static uint64_t Pack(const Eigen::Vector3i& c);
  const Cell* Find(const Eigen::Vector3i& c) const;
  // Open addressing (linear probing, at most half full) from a packed cell key to its index
  // in cells_: a search reads up to 27 cells, so the lookup must be cheap.
  static size_t Hash(uint64_t key);
  uint32_t FindIndex(uint64_t key) const;
  uint32_t Insert(const Eigen::Vector3i& c);  // the cell's index, creating it when absent

  double cell_, inv_;
  std::vector<std::pair<uint64_t, uint32_t>> table_;  // (key, cell index); kEmptyKey: free
  size_t mask_ = 0;
  std::vector<Cell> cells_;
  std::vector<Eigen::Vector3i> cell_coords_;  // per cell
  std::vector<Where> where_;                  // per slot
  size_t size_ = 0;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), hi_ = Eigen::Vector3i::Zero();  // occupied cells
};

}  // namespace ceilsim::localization
