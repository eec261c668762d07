// parallel_chunks.h: fixed chunks, the same chunk-to-thread assignment, threads kept between
// calls, nested fork-joins and exceptions.
#include "ceilsim/core/parallel_chunks.h"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace ceilsim::parallel {
namespace {

TEST(ParallelChunks, EveryItemOnceAndChunkCOnThreadCModT) {
  for (const int threads : {1, 2, 3, 5}) {
    const size_t items = 1003, chunk = 10;  // 101 chunks, the last of 3 items
    std::vector<int> hits(items, 0);
    std::vector<std::thread::id> by(ChunkCount(items, chunk));
    ForEachChunk(items, chunk, threads, [&](size_t c, size_t b, size_t e) {
      EXPECT_EQ(b, c * chunk);
      EXPECT_EQ(e, std::min(items, b + chunk));
      by[c] = std::this_thread::get_id();
      for (size_t i = b; i < e; ++i) ++hits[i];
    });
    for (size_t i = 0; i < items; ++i) ASSERT_EQ(hits[i], 1) << i << " threads " << threads;
    // Chunk c runs on the same thread as chunk c + T, and chunk 0 on the caller.
    EXPECT_EQ(by[0], std::this_thread::get_id());
    for (size_t c = 0; c + size_t(threads) < by.size(); ++c) EXPECT_EQ(by[c], by[c + threads]);
    std::set<std::thread::id> distinct(by.begin(), by.end());
    EXPECT_EQ(distinct.size(), size_t(threads));
  }
}

TEST(ParallelChunks, ThreadsAreKeptBetweenCalls) {
  std::set<std::thread::id> first, later;
  std::mutex m;
  ForEachChunk(4, 1, 4, [&](size_t, size_t, size_t) {
    std::lock_guard<std::mutex> lock(m);
    first.insert(std::this_thread::get_id());
  });
  ASSERT_EQ(first.size(), 4u);
  for (int call = 0; call < 50; ++call)
    ForEachChunk(6, 2, 3, [&](size_t, size_t, size_t) {  // fewer workers than the pool has
      std::lock_guard<std::mutex> lock(m);
      later.insert(std::this_thread::get_id());
    });
  EXPECT_EQ(later.size(), 3u);
  for (const std::thread::id& id : later) EXPECT_TRUE(first.count(id)) << "a new thread";
}

TEST(ParallelChunks, NestedForkJoinsAndAnotherCallersPool) {
  std::atomic<long> sum{0};
  ForEachChunk(8, 1, 4, [&](size_t c, size_t, size_t) {
    ForEachChunk(100, 7, 3, [&](size_t, size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) sum += long(c * 1000 + i);
    });
  });
  // Each outer chunk c adds 100 c 1000 + (0 + ... + 99).
  long expected = 0;
  for (long c = 0; c < 8; ++c) expected += 100 * c * 1000 + 4950;
  EXPECT_EQ(sum.load(), expected);
  // A thread of its own forks with its own pool while this one does.
  std::atomic<long> other{0};
  std::thread t([&] {
    for (int k = 0; k < 20; ++k)
      ForEachChunk(64, 8, 2, [&](size_t, size_t b, size_t e) { other += long(e - b); });
  });
  for (int k = 0; k < 20; ++k) ForEachChunk(64, 8, 2, [&](size_t, size_t, size_t) {});
  t.join();
  EXPECT_EQ(other.load(), 20 * 64);
}

TEST(ParallelChunks, AnExceptionOnTheCallerIsRethrownAfterTheWorkersFinish) {
  std::atomic<int> finished{0};
  EXPECT_THROW(ForEachChunk(4, 1, 4,
                            [&](size_t c, size_t, size_t) {
                              if (c == 0) throw std::runtime_error("chunk 0");
                              std::this_thread::sleep_for(std::chrono::milliseconds(20));
                              ++finished;
                            }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 3);  // every worker's chunk ran to its end before the throw left
  int after = 0;  // and the pool still works
  ForEachChunk(4, 1, 2, [&](size_t, size_t, size_t) {});
  ForEachChunk(1, 1, 4, [&](size_t, size_t b, size_t e) { after += int(e - b); });
  EXPECT_EQ(after, 1);
}

}  // namespace
}  // namespace ceilsim::parallel
