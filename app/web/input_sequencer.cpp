#include "web/input_sequencer.h"

namespace ceilsim::web {

std::vector<gui::InputEvent> InputSequencer::Accept(const std::string& page_id, uint64_t sequence,
                                                    std::vector<gui::InputEvent> events, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Pages that vanished without saying so: forget them after a minute of silence.
  for (auto it = pages_.begin(); it != pages_.end();)
    it = now - it->second.last_seen > std::chrono::minutes(1) && it->first != page_id ? pages_.erase(it) : ++it;
  Page& p = pages_[page_id];
  p.last_seen = now;
  std::vector<gui::InputEvent> out;
  if (sequence < p.next) return out;  // duplicate
  if (p.held.empty()) p.waiting_since = now;
  p.held[sequence] = std::move(events);
  // Release the run that starts at `next`; skip a gap that waited too long.
  for (;;) {
    auto first = p.held.begin();
    if (first == p.held.end()) break;
    const bool gap = first->first != p.next;
    if (gap && now - p.waiting_since < max_wait_ && p.held.size() <= max_held_) break;
    out.insert(out.end(), first->second.begin(), first->second.end());
    p.next = first->first + 1;
    p.held.erase(first);
    p.waiting_since = now;
  }
  return out;
}

void InputSequencer::Forget(const std::string& page) {
  std::lock_guard<std::mutex> lock(mutex_);
  pages_.erase(page);
}

}  // namespace ceilsim::web
