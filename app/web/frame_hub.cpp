#include "web/frame_hub.h"

namespace ceilsim::web {

void FrameHub::Publish(int width, int height, std::string jpeg) {
  auto f = std::make_shared<EncodedFrame>();
  f->width = width;
  f->height = height;
  f->jpeg = std::move(jpeg);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f->sequence = latest_ ? latest_->sequence + 1 : 1;
    latest_ = std::move(f);
  }
  cv_.notify_all();
}

std::shared_ptr<const EncodedFrame> FrameHub::WaitNewer(uint64_t after, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || (latest_ && latest_->sequence > after); });
  if (closed_ || !latest_ || latest_->sequence <= after) return nullptr;
  return latest_;
}

std::shared_ptr<const EncodedFrame> FrameHub::Latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

void FrameHub::Close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

bool FrameHub::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

}  // namespace ceilsim::web
