#pragma once
// The latest encoded frame, shared by every viewer: the render thread publishes, each viewer's
// stream waits for a frame newer than the one it sent. Nobody queues frames, so a slow viewer
// skips to the newest one and never holds up the render thread (latest frame wins).
//
// A frame is whole, or a delta (docs/web.md "Delta frames"): the pixels that changed since the
// latest whole frame, its `base`, as an atlas JPEG and the rectangles it carries. Deltas over
// one base are cumulative, so a viewer that has drawn the base may skip any delta and draw only
// the newest; one that has not gets the base first. Viewers that cannot draw deltas (a plain
// `<img src=/stream>`) register as whole viewers, and while one is connected only whole frames
// are published.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "web/frame_delta.h"

namespace ceilsim::web {

struct EncodedFrame {
  uint64_t sequence = 0;  // 1, 2, ... in publication order
  int width = 0, height = 0;
  std::string jpeg;                          // the frame, or a delta's atlas
  std::vector<DeltaRect> rects;              // a delta: where the atlas' pieces go
  std::shared_ptr<const EncodedFrame> base;  // a delta: the whole frame it is drawn over
  bool whole() const { return base == nullptr; }
  uint64_t key() const { return base ? base->sequence : sequence; }  // the whole frame it needs
};

class FrameHub {
 public:
  void Publish(int width, int height, std::string jpeg);  // a whole frame
  // A delta over the latest whole frame; false (nothing published) when there is none or its
  // size differs.
  bool PublishDelta(int width, int height, std::string atlas_jpeg, std::vector<DeltaRect> rects);
  // The newest frame if its sequence is above `after`, waiting up to `timeout`; nullptr on
  // timeout or once Close() was called.
  std::shared_ptr<const EncodedFrame> WaitNewer(uint64_t after, std::chrono::milliseconds timeout);
  std::shared_ptr<const EncodedFrame> Latest() const;
  // Wakes every waiter; later waits return at once.
  void Close();
  bool closed() const;

  // Whole viewers: AddWholeViewer calls the whole-frame request (set by the render loop), so
  // that the picture is published whole at once, not only at the next change.
  void AddWholeViewer();
  void RemoveWholeViewer();
  int whole_viewers() const;
  void SetWholeRequest(std::function<void()> request);  // nullptr: none (called under the lock)

 private:
  void PublishLocked(std::shared_ptr<EncodedFrame> f);
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::shared_ptr<const EncodedFrame> latest_, latest_whole_;
  bool closed_ = false;
  int whole_viewers_ = 0;
  std::function<void()> whole_request_;
};

}  // namespace ceilsim::web
