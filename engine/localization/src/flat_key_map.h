#pragma once
// An open-addressing hash map from a 64-bit key to a 32-bit index (linear probing over a
// power-of-two table at most half full, SplitMix64 slots), for the voxel maps of the loop:
// one probe sequence in one flat array instead of std::unordered_map's bucket and node.
// The key ~0 is reserved (no PackedVoxelKey has all 64 bits set). No erase.
#include <cstdint>
#include <utility>
#include <vector>

namespace ceilsim::localization::detail {

class FlatKeyMap {
 public:
  static constexpr uint64_t kEmpty = ~uint64_t(0);
  FlatKeyMap() { Clear(); }

  // The index stored for key, inserting `value` first when absent (*fresh says which).
  uint32_t FindOrInsert(uint64_t key, uint32_t value, bool* fresh) {
    if (2 * (size_ + 1) > table_.size()) Grow();
    for (size_t s = Slot(key);; s = (s + 1) & mask_) {
      if (table_[s].first == key) {
        *fresh = false;
        return table_[s].second;
      }
      if (table_[s].first == kEmpty) {
        table_[s] = {key, value};
        ++size_;
        *fresh = true;
        return value;
      }
    }
  }
  void Clear() {
    table_.assign(64, {kEmpty, 0});
    mask_ = table_.size() - 1;
    size_ = 0;
  }
  size_t size() const { return size_; }

 private:
  size_t Slot(uint64_t key) const {
    uint64_t z = key + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return size_t(z ^ (z >> 31)) & mask_;
  }
  void Grow() {
    std::vector<std::pair<uint64_t, uint32_t>> old;
    old.swap(table_);
    table_.assign(old.size() * 2, {kEmpty, 0});
    mask_ = table_.size() - 1;
    for (const auto& e : old) {
      if (e.first == kEmpty) continue;
      size_t s = Slot(e.first);
      while (table_[s].first != kEmpty) s = (s + 1) & mask_;
      table_[s] = e;
    }
  }
  std::vector<std::pair<uint64_t, uint32_t>> table_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

}  // namespace ceilsim::localization::detail
