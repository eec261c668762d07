#include "ceilsim/core/cell_hash_table.h"

#include <gtest/gtest.h>

#include <map>

#include "ceilsim/core/random.h"

namespace ceilsim {
namespace {

TEST(CellKey, PackRoundTripsAndKeepsLexicographicOrder) {
  const Eigen::Vector3i a(-5, 7, -1000000), b(-5, 8, -1000000), c(-4, -1000000, 0);
  EXPECT_EQ(UnpackCellKey(PackCellKey(a)), a);
  EXPECT_EQ(UnpackCellKey(PackCellKey(c)), c);
  EXPECT_LT(PackCellKey(a), PackCellKey(b));
  EXPECT_LT(PackCellKey(b), PackCellKey(c));
  EXPECT_NE(PackCellKey({kCellIndexLimit, kCellIndexLimit, kCellIndexLimit}),
            CellHashTable::kEmpty);
}

// Random inserts and erases (many colliding in a small key space) agree with std::map.
TEST(CellHashTable, AgreesWithStdMapUnderInsertAndErase) {
  CellHashTable t;
  std::map<uint64_t, uint32_t> ref;
  Rng rng(7);
  for (int step = 0; step < 200000; ++step) {
    const Eigen::Vector3i c(int(rng.Bits() % 40) - 20, int(rng.Bits() % 40) - 20,
                            int(rng.Bits() % 8));
    const uint64_t key = PackCellKey(c);
    if (rng.Uniform() < 0.6) {
      bool inserted = false;
      uint32_t& v = t.FindOrInsert(key, uint32_t(step), &inserted);
      EXPECT_EQ(inserted, ref.count(key) == 0);
      if (inserted) ref[key] = uint32_t(step);
      EXPECT_EQ(v, ref[key]);
    } else {
      EXPECT_EQ(t.Erase(key), ref.erase(key) == 1);
    }
    ASSERT_EQ(t.size(), ref.size());
  }
  for (const auto& [key, value] : ref) EXPECT_EQ(t.Find(key), value);
  size_t found = 0;
  for (const auto& e : t.slots())
    if (e.key != CellHashTable::kEmpty) ++found;
  EXPECT_EQ(found, ref.size());
  EXPECT_LE(2 * t.size(), t.capacity());
  EXPECT_EQ(t.Find(PackCellKey({100, 100, 100})), CellHashTable::kNone);
}

}  // namespace
}  // namespace ceilsim
