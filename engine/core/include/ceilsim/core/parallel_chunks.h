#pragma once
// Deterministic fork-join over fixed chunks: item ranges [c*chunk, (c+1)*chunk) are the same
// whatever the thread count and each chunk writes only its own outputs (the caller reduces
// per-chunk slots in chunk order), so results are bit-identical for 1, 2 or N threads.
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace ceilsim::parallel {

inline size_t ChunkCount(size_t items, size_t chunk) { return (items + chunk - 1) / chunk; }

// 0 = every core.
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return int(std::max(1u, std::thread::hardware_concurrency()));
}

// Calls fn(chunk_index, begin, end) for every chunk; thread t takes chunks t, t+T, t+2T, ...
template <typename Fn>
void ForEachChunk(size_t items, size_t chunk, int threads, const Fn& fn) {
  const size_t chunks = ChunkCount(items, chunk);
  const size_t workers =
      std::clamp<size_t>(size_t(std::max(threads, 1)), 1, std::max<size_t>(chunks, 1));
  auto run = [&](size_t t) {
    for (size_t c = t; c < chunks; c += workers) fn(c, c * chunk, std::min(items, (c + 1) * chunk));
  };
  if (workers == 1) {
    run(0);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (size_t t = 1; t < workers; ++t) pool.emplace_back(run, t);
  run(0);
  for (std::thread& th : pool) th.join();
}

}  // namespace ceilsim::parallel
