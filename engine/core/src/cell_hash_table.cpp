#include "ceilsim/core/cell_hash_table.h"

#include <cassert>

namespace ceilsim {

uint32_t& CellHashTable::FindOrInsert(uint64_t key, uint32_t value, bool* inserted) {
  assert(key != kEmpty);
  if (2 * (size_ + 1) > slots_.size()) Rehash(2 * slots_.size());
  size_t s = Slot(key);
  for (;; s = (s + 1) & mask_) {
    if (slots_[s].key == key) {
      if (inserted) *inserted = false;
      return slots_[s].value;
    }
    if (slots_[s].key == kEmpty) break;
  }
  slots_[s] = {key, value};
  ++size_;
  if (inserted) *inserted = true;
  return slots_[s].value;
}

bool CellHashTable::Erase(uint64_t key) {
  size_t s = Slot(key);
  for (;; s = (s + 1) & mask_) {
    if (slots_[s].key == key) break;
    if (slots_[s].key == kEmpty) return false;
  }
  // Backward-shift deletion: move later members of the probe run into the hole when their
  // home slot does not lie cyclically in (hole, j].
  size_t hole = s;
  for (size_t j = (s + 1) & mask_; slots_[j].key != kEmpty; j = (j + 1) & mask_) {
    const size_t home = Slot(slots_[j].key);
    const bool home_in_range = hole <= j ? (hole < home && home <= j) : (hole < home || home <= j);
    if (!home_in_range) {
      slots_[hole] = slots_[j];
      hole = j;
    }
  }
  slots_[hole].key = kEmpty;
  --size_;
  return true;
}

void CellHashTable::Clear() {
  for (Entry& e : slots_) e.key = kEmpty;
  size_ = 0;
}

void CellHashTable::Rehash(size_t capacity) {
  std::vector<Entry> old = std::move(slots_);
  slots_.assign(capacity, Entry{kEmpty, 0});
  mask_ = capacity - 1;
  size_ = 0;
  for (const Entry& e : old) {
    if (e.key == kEmpty) continue;
    size_t s = Slot(e.key);
    while (slots_[s].key != kEmpty) s = (s + 1) & mask_;
    slots_[s] = e;
    ++size_;
  }
}

}  // namespace ceilsim
