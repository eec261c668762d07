#pragma once
// One thread that runs jobs one at a time in the order they were submitted, at most `depth`
// of them waiting: the ground-truth scoring of frame k runs beside the robot's step k + 1
// (docs/evaluation.md "Scoring beside the next step"). A job may read and write only what no
// one else touches until Wait() returns; each then sees exactly the state the jobs before it
// left, so the results are the same bytes whatever the timing.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace ceilsim {

class ScoringQueue {
 public:
  // `nice` (Linux: the thread's own nice value, raised from the process's; 0 = as the caller)
  // lets the robot's step take a core first whenever both want it, so the jobs fill the time
  // the step leaves idle. Only when the jobs run, never what they compute, depends on it.
  explicit ScoringQueue(size_t depth, int nice = 0) : depth_(depth < 1 ? 1 : depth), nice_(nice) {}
  ScoringQueue(const ScoringQueue&) = delete;
  ScoringQueue& operator=(const ScoringQueue&) = delete;
  ~ScoringQueue() {
    {
      std::unique_lock<std::mutex> lock(m_);
      idle_.wait(lock, [this] { return jobs_.empty() && !running_; });
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  // Queues `job`; waits first while `depth` jobs are queued. Rethrows (once) the exception
  // of a job that failed; the jobs after a failed one are dropped.
  void Submit(std::function<void()> job) {
    std::unique_lock<std::mutex> lock(m_);
    if (!thread_.joinable()) thread_ = std::thread([this] { Work(); });
    idle_.wait(lock, [this] { return jobs_.size() < depth_ || error_; });
    Rethrow();
    jobs_.push_back(std::move(job));
    lock.unlock();
    wake_.notify_all();
  }

  // Returns when every submitted job has run; rethrows (once) a failed job's exception.
  void Wait() {
    std::unique_lock<std::mutex> lock(m_);
    idle_.wait(lock, [this] { return jobs_.empty() && !running_; });
    Rethrow();
  }

 private:
  void Rethrow() {  // with m_ held
    if (!error_) return;
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
  void Work() {
#if defined(__linux__)
    if (nice_ > 0) {  // best effort: a thread may always lower its own priority
      const int tid = int(syscall(SYS_gettid));
      (void)setpriority(PRIO_PROCESS, id_t(tid), getpriority(PRIO_PROCESS, id_t(tid)) + nice_);
    }
#endif
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stop_
      std::function<void()> job = std::move(jobs_.front());
      jobs_.pop_front();
      running_ = true;
      lock.unlock();
      std::exception_ptr error;
      try {
        job();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      running_ = false;
      if (error) {
        error_ = error;
        jobs_.clear();
      }
      idle_.notify_all();
    }
  }

  const size_t depth_;
  const int nice_;
  std::mutex m_;
  std::condition_variable wake_, idle_;
  std::deque<std::function<void()>> jobs_;
  bool running_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace ceilsim
