#pragma once
// Deterministic fork-join over fixed chunks: item ranges [c*chunk, (c+1)*chunk) are the same
// whatever the thread count and each chunk writes only its own outputs (the caller reduces
// per-chunk slots in chunk order), so results are bit-identical for 1, 2 or N threads.
//
// The threads are kept between calls: each calling thread has its own pool of workers
// (thread_local, grown on demand, joined when the calling thread ends), so a step's dozen
// fork-joins start no threads after the first frame. A job run on a pool's worker that forks
// again uses that worker's own pool; one run on the caller (job 0) forks on threads of its own,
// as every call did before the pool. Which chunks a thread takes is fixed
// (thread t: chunks t, t+T, ...), as before the pool.
#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace ceilsim::parallel {

inline size_t ChunkCount(size_t items, size_t chunk) { return (items + chunk - 1) / chunk; }

// 0 = every core.
inline int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return int(std::max(1u, std::thread::hardware_concurrency()));
}

// Workers kept for one calling thread. Run(n, job) calls job(0) on the caller and job(1) ..
// job(n - 1) on workers, and returns when all have returned. An exception in a worker's job
// ends the program (as in a std::thread); one in job(0) is rethrown after the workers finish.
class Pool {
 public:
  Pool() = default;
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    start_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  void Run(size_t n, const std::function<void(size_t)>& job) {
    if (n <= 1) {
      if (n == 1) job(0);
      return;
    }
    if (busy_) {
      // A fork-join inside job(0) of this pool's own call: its workers are taken, so this one
      // runs on threads of its own.
      std::vector<std::thread> extra;
      extra.reserve(n - 1);
      for (size_t t = 1; t < n; ++t) extra.emplace_back(job, t);
      std::exception_ptr error;
      try {
        job(0);
      } catch (...) {
        error = std::current_exception();
      }
      for (std::thread& t : extra) t.join();
      if (error) std::rethrow_exception(error);
      return;
    }
    busy_ = true;
    while (threads_.size() < n - 1) {
      const size_t index = threads_.size() + 1;
      threads_.emplace_back([this, index] { Work(index); });
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &job;
      n_ = n;
      pending_ = n - 1;
      ++generation_;
    }
    start_.notify_all();
    std::exception_ptr error;
    try {
      job(0);
    } catch (...) {
      error = std::current_exception();
    }
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
    lock.unlock();
    busy_ = false;
    if (error) std::rethrow_exception(error);
  }

 private:
  void Work(size_t index) {
    size_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= n_) continue;  // this call needs fewer workers than the pool has
      const std::function<void(size_t)>* job = job_;
      lock.unlock();
      (*job)(index);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::mutex m_;
  std::condition_variable start_, done_;
  std::vector<std::thread> threads_;
  const std::function<void(size_t)>* job_ = nullptr;
  size_t n_ = 0, pending_ = 0;
  unsigned long long generation_ = 0;
  bool stop_ = false;
  bool busy_ = false;  // in Run (only the owning thread reads or writes it)
};

// The calling thread's pool.
inline Pool& LocalPool() {
  thread_local Pool pool;
  return pool;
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
  LocalPool().Run(workers, run);
}

}  // namespace ceilsim::parallel
