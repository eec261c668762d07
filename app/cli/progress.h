#pragma once
// Progress of a long verb on stderr. On a terminal: one line redrawn in place, at most five
// times a second: "[#####.....] 120/718 frames  8.1/s  1:13 left". Otherwise (a log, a pipe):
// a plain line at every tenth of the way, so logs stay short and readable.
#include <chrono>
#include <cstddef>
#include <string>

namespace ceilsim::cli {

class Progress {
 public:
  Progress(std::string unit, size_t total);
  void Update(size_t done);
  // Ends the terminal line (once).
  void Finish();
  // The line as shown for `done` after `elapsed_s` (for tests).
  static std::string Line(size_t done, size_t total, double elapsed_s, const std::string& unit,
                          bool bar);

 private:
  std::string unit_;
  size_t total_;
  bool tty_;
  bool finished_ = false;
  int last_tenth_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace ceilsim::cli
