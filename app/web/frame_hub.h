#pragma once
// The latest encoded frame, shared by every viewer: the render thread publishes, each viewer's
// stream waits for a frame newer than the one it sent. Nobody queues frames, so a slow viewer
// skips to the newest one and never holds up the render thread (latest frame wins).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

namespace ceilsim::web {

struct EncodedFrame {
  uint64_t sequence = 0;  // 1, 2, ... in publication order
  int width = 0, height = 0;
  std::string jpeg;
};

class FrameHub {
 public:
  void Publish(int width, int height, std::string jpeg);
  // The newest frame if its sequence is above `after`, waiting up to `timeout`; nullptr on
  // timeout or once Close() was called.
  std::shared_ptr<const EncodedFrame> WaitNewer(uint64_t after, std::chrono::milliseconds timeout);
  std::shared_ptr<const EncodedFrame> Latest() const;
  // Wakes every waiter; later waits return at once.
  void Close();
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::shared_ptr<const EncodedFrame> latest_;
  bool closed_ = false;
};

}  // namespace ceilsim::web
