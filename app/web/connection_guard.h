#pragma once
// What keeps slow and hostile clients from stalling `ceilsim serve` (docs/reliability.md).
//
// cpp-httplib serves each connection on a pool thread, and reads a request header with a
// timeout per recv() only: a client that sends a byte every few seconds (or nothing) holds its
// thread forever, and 64 of them starved a pool of 20. Here:
//   - every connection gets its own thread (GrowingPool, up to a cap), so a waiting client
//     costs a sleeping thread, never somebody else's turn;
//   - a request header must be complete within `header_timeout` and its body within
//     `body_timeout`, however slowly the bytes trickle (DeadlineStream);
//   - ConnectionLimiter caps the connections a client address may hold, and those still
//     waiting for their header: over the cap the oldest waiting one of that address (if it has
//     waited `evict_after`) makes room, else the new connection is refused at once (503).
//     Connections that sent their header (the viewers' streams) are never evicted.
// The token is checked (pre-routing) once the header is in, before any body is read.
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "web/guard_options.h"

namespace ceilsim::web {

// Admission bookkeeping, thread-safe. One Connection per accepted socket.
class ConnectionLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  struct Connection {
    std::string address;
    Clock::time_point since;
    bool waiting = true;               // no complete header yet
    std::atomic<bool> evicted{false};  // the limiter asks its thread to close it
  };

  explicit ConnectionLimiter(GuardOptions options) : options_(options) {}
  // A connection from `address`, or nullptr when it is refused.
  std::shared_ptr<Connection> Admit(const std::string& address,
                                    Clock::time_point now = Clock::now());
  // The header is in: the connection no longer counts as waiting (and is never evicted).
  void HeaderReceived(const std::shared_ptr<Connection>& c);
  // Back to waiting (keep-alive: the next request's header has not come yet).
  void AwaitingHeader(const std::shared_ptr<Connection>& c, Clock::time_point now = Clock::now());
  void Release(const std::shared_ptr<Connection>& c);
  int Count(const std::string& address) const;
  int Waiting(const std::string& address) const;
  int Total() const;
  // Under the mutex: Admit changes them on the connections' threads.
  uint64_t refused() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return refused_;
  }
  uint64_t evicted() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return evicted_;
  }

 private:
  bool EvictOldestWaiting(const std::string* address, Clock::time_point now);  // under mutex_
  GuardOptions options_;
  mutable std::mutex mutex_;
  std::map<std::string, std::list<std::shared_ptr<Connection>>> by_address_;
  int total_ = 0;
  uint64_t refused_ = 0, evicted_ = 0;
};

// A TaskQueue that starts a thread whenever no idle one is free, up to `max_threads`; threads
// are kept for reuse until shutdown.
class GrowingPool : public httplib::TaskQueue {
 public:
  explicit GrowingPool(size_t max_threads) : max_threads_(max_threads) {}
  ~GrowingPool() override;
  void enqueue(std::function<void()> fn) override;
  void shutdown() override;

 private:
  void Worker();
  const size_t max_threads_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  size_t idle_ = 0;
  bool shutdown_ = false;
};

// httplib's server with its connection loop replaced by the guarded one above.
class GuardedServer : public httplib::Server {
 public:
  explicit GuardedServer(GuardOptions options);
  const ConnectionLimiter& limiter() const { return limiter_; }
  // After bind_to_port: widens the listen backlog (httplib listens with 5, so a burst of
  // connections had its handshakes dropped and retried a second later). False on failure.
  bool WidenBacklog(int backlog = 1024);

 private:
  bool process_and_close_socket(socket_t sock) override;
  bool Serve(socket_t sock, const std::shared_ptr<ConnectionLimiter::Connection>& c);
  bool Stopping() const { return svr_sock_ == INVALID_SOCKET; }
  GuardOptions options_;
  ConnectionLimiter limiter_;
};

}  // namespace ceilsim::web
