#include "web/frame_hub.h"

namespace ceilsim::web {

void FrameHub::PublishLocked(std::shared_ptr<EncodedFrame> f) {
  f->sequence = latest_ ? latest_->sequence + 1 : 1;
  if (f->whole()) latest_whole_ = f;
  latest_ = std::move(f);
}

void FrameHub::Publish(int width, int height, std::string jpeg) {
  auto f = std::make_shared<EncodedFrame>();
  f->width = width;
  f->height = height;
  f->jpeg = std::move(jpeg);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    PublishLocked(std::move(f));
  }
  cv_.notify_all();
}

bool FrameHub::PublishDelta(int width, int height, std::string atlas_jpeg,
                            std::vector<DeltaRect> rects) {
  auto f = std::make_shared<EncodedFrame>();
  f->width = width;
  f->height = height;
  f->jpeg = std::move(atlas_jpeg);
  f->rects = std::move(rects);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!latest_whole_ || latest_whole_->width != width || latest_whole_->height != height)
      return false;
    f->base = latest_whole_;
    PublishLocked(std::move(f));
  }
  cv_.notify_all();
  return true;
}

std::shared_ptr<const EncodedFrame> FrameHub::WaitNewer(uint64_t after,
                                                        std::chrono::milliseconds timeout) {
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

void FrameHub::AddWholeViewer() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++whole_viewers_;
  if (whole_request_) whole_request_();
}

void FrameHub::RemoveWholeViewer() {
  std::lock_guard<std::mutex> lock(mutex_);
  --whole_viewers_;
}

int FrameHub::whole_viewers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return whole_viewers_;
}

void FrameHub::SetWholeRequest(std::function<void()> request) {
  std::lock_guard<std::mutex> lock(mutex_);
  whole_request_ = std::move(request);
}

}  // namespace ceilsim::web
