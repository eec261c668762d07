#pragma once
// Integer cell indices and an open-addressing hash table from a packed cell key to a 32-bit
// value. Linear probing over a power-of-two table kept at most half full; erase by backward
// shift (Knuth, TAOCP vol. 3, 6.4 Algorithm R), so no tombstones. Deterministic: the layout
// depends only on the sequence of operations.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ceilsim {

// Cell indices fit in 21 signed bits per axis: |index| < 2^20.
constexpr int32_t kCellIndexLimit = (1 << 20) - 2;

// Packs (i, j, k) as three biased 21-bit fields; the unsigned order of keys is the
// lexicographic order of (i, j, k).
inline uint64_t PackCellKey(const Eigen::Vector3i& c) {
  constexpr int64_t kBias = int64_t(1) << 20;
  return (uint64_t(c.x() + kBias) << 42) | (uint64_t(c.y() + kBias) << 21) |
         uint64_t(c.z() + kBias);
}
inline Eigen::Vector3i UnpackCellKey(uint64_t key) {
  constexpr int64_t kBias = int64_t(1) << 20;
  constexpr uint64_t kMask = (uint64_t(1) << 21) - 1;
  return {int(int64_t((key >> 42) & kMask) - kBias), int(int64_t((key >> 21) & kMask) - kBias),
          int(int64_t(key & kMask) - kBias)};
}

class CellHashTable {
 public:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  static constexpr uint64_t kEmpty = ~uint64_t(0);  // no packed key has all 64 bits set

  CellHashTable() { Rehash(16); }

  // The value stored for key, or kNone.
  uint32_t Find(uint64_t key) const {
    for (size_t s = Slot(key);; s = (s + 1) & mask_) {
      if (slots_[s].key == key) return slots_[s].value;
      if (slots_[s].key == kEmpty) return kNone;
    }
  }
  // Asks the processor to load the cache line where key's probe starts (a hint: no effect on
  // any result). A loop over keys prefetches a few keys ahead to overlap the misses.
  void Prefetch(uint64_t key) const { __builtin_prefetch(&slots_[Slot(key)]); }
  // The value for key, inserting `value` first when the key is absent.
  uint32_t& FindOrInsert(uint64_t key, uint32_t value, bool* inserted);
  // Removes key if present; returns whether it was.
  bool Erase(uint64_t key);
  void Clear();

  size_t size() const { return size_; }
  size_t capacity() const { return slots_.size(); }
  size_t Bytes() const { return slots_.capacity() * sizeof(Entry); }

  struct Entry {
    uint64_t key;
    uint32_t value;
  };
  const std::vector<Entry>& slots() const { return slots_; }

 private:
  // SplitMix64 finaliser (Steele, Lea & Flood 2014) spreads the packed fields over all bits.
  size_t Slot(uint64_t key) const {
    uint64_t z = key + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return size_t(z ^ (z >> 31)) & mask_;
  }
  void Rehash(size_t capacity);

  std::vector<Entry> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

}  // namespace ceilsim
