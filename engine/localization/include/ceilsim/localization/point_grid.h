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
  // Storage (docs/localization.md "The ICP target's upkeep, part 3"): cells are grouped in blocks
  // of 4 x 4 x 4, found through one open-addressing table of block keys, each block holding its 64
  // cells' spans; a cell's points (with their slots) lie contiguously in one shared pool, in a
  // span of capacity 4, 8, 16, ... that moves to a larger one when full. A query's 3 x 3 x 3
  // neighbourhood then costs one or a few table probes and reads each cell's points in one run.
  struct Entry {
    Eigen::Vector3d p;
    uint32_t slot;
  };
  struct Span {
    uint32_t begin = 0, count = 0, capacity = 0;  // in pool_
  };
  static constexpr int kBlockBits = 2;  // 4 cells a side
  static constexpr int kBlockCells = 1 << (3 * kBlockBits);
  struct Block {
    Span cells[kBlockCells];
  };
  struct Where {
    uint32_t cell = kNone;  // block * kBlockCells + cell in block
    uint32_t index = 0;     // within the cell's span
  };
  // Reads cells one after another, keeping the last block found (a box walked with z innermost
  // mostly stays in one block).
  class Reader;
  static constexpr uint32_t kNone = 0xffffffffu;
  static constexpr uint64_t kEmptyKey = ~uint64_t(0);  // no packed key has all bits set
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;
  static uint64_t Pack(const Eigen::Vector3i& c);
  static size_t Hash(uint64_t key);
  uint32_t FindBlock(uint64_t key) const;          // kNone when absent
  uint32_t InsertBlock(const Eigen::Vector3i& b);  // the block's index, creating it when absent
  Span& SpanOf(uint32_t cell) { return blocks_[cell / kBlockCells].cells[cell % kBlockCells]; }
  Eigen::Vector3i CellCoords(uint32_t cell) const;
  void Grow(Span* span);  // moves the span to one of twice its capacity (4 when empty)

  double cell_, inv_;
  std::vector<std::pair<uint64_t, uint32_t>> table_;  // (block key, block index); kEmptyKey: free
  size_t mask_ = 0;
  std::vector<Block> blocks_;
  std::vector<Eigen::Vector3i> block_coords_;  // per block
  std::vector<Entry> pool_;
  std::vector<std::vector<uint32_t>> free_;  // per capacity class (4 << class): free spans' begins
  std::vector<Where> where_;                 // per slot
  size_t size_ = 0;
  bool bounded_ = false;  // lo_, hi_ hold the first cell occupied since Clear()
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), hi_ = Eigen::Vector3i::Zero();  // occupied cells
};

}  // namespace ceilsim::localization
