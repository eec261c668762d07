#pragma once
// Puts a page's input batches back in order. The page numbers its batches (1, 2, ...) and keeps
// up to a few requests in flight, so a batch can overtake the one before it on another
// connection; a batch that arrives early waits here until the gap is filled. A gap that stays
// open (a request lost with its connection) is skipped after `max_wait` or once `max_held`
// batches are waiting, so input never stalls.
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "gui/platform.h"

namespace ceilsim::web {

class InputSequencer {
 public:
  using Clock = std::chrono::steady_clock;
  explicit InputSequencer(std::chrono::milliseconds max_wait = std::chrono::milliseconds(500), size_t max_held = 16)
      : max_wait_(max_wait), max_held_(max_held) {}

  // Returns the events that may be applied now, in order (empty when `sequence` must wait).
  // A sequence at or below one already released is a duplicate and dropped.
  std::vector<gui::InputEvent> Accept(const std::string& page, uint64_t sequence, std::vector<gui::InputEvent> events,
                                      Clock::time_point now = Clock::now());
  // Forgets a page (it closed).
  void Forget(const std::string& page);

 private:
  struct Page {
    uint64_t next = 1;
    std::map<uint64_t, std::vector<gui::InputEvent>> held;
    Clock::time_point waiting_since;
    Clock::time_point last_seen;
  };
  std::chrono::milliseconds max_wait_;
  size_t max_held_;
  std::mutex mutex_;
  std::map<std::string, Page> pages_;
};

}  // namespace ceilsim::web
