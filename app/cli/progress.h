#pragma once
// Progress of a long verb on stderr. On a terminal: one line redrawn in place, at most five
// times a second: "[#####.....] 120/718 frames  8.1/s  1:13 left". Otherwise (a log, a pipe):
// a plain line at every tenth of the way, so logs stay short and readable. When the total is
// only a cap (exploration stops when nothing is left to explore, at the latest after `total`
// steps), the time left reads "at most 1:13 left". A note (e.g. the coverage) may follow.
#include <chrono>
#include <cstddef>
#include <string>

namespace ceilsim::cli {

class Progress {
 public:
  Progress(std::string unit, size_t total, bool total_is_cap = false);
  void Update(size_t done, const std::string& note = {});
  // Ends the terminal line (once).
  void Finish();
  // The line as shown for `done` after `elapsed_s` (for tests).
  static std::string Line(size_t done, size_t total, double elapsed_s, const std::string& unit,
                          bool bar, bool total_is_cap = false, const std::string& note = {});

 private:
  std::string unit_;
  size_t total_;
  bool cap_;
  bool tty_;
  bool finished_ = false;
  int last_tenth_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace ceilsim::cli
