#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ceilsim::cli {

Progress::Progress(std::string unit, size_t total, bool total_is_cap)
    : unit_(std::move(unit)),
      total_(total),
      cap_(total_is_cap),
      tty_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

std::string Progress::Line(size_t done, size_t total, double elapsed_s, const std::string& unit,
                           bool bar, bool total_is_cap, const std::string& note) {
  const double rate = elapsed_s > 0 ? double(done) / elapsed_s : 0.0;
  std::string left = "-";
  if (rate > 0 && done <= total) {
    const long s = std::lround(double(total - done) / rate);
    char b[32];
    std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
    left = b;
  }
  char text[160];
  std::snprintf(text, sizeof text, "%zu/%zu %s  %.1f/s  %s%s left", done, total, unit.c_str(), rate,
                total_is_cap && left != "-" ? "at most " : "", left.c_str());
  const std::string tail = note.empty() ? std::string(text) : std::string(text) + "  " + note;
  if (!bar) return tail;
  const int width = 30;
  const int filled = total ? int(width * std::min(1.0, double(done) / double(total))) : width;
  std::string line = "[";
  line.append(size_t(filled), '#').append(size_t(width - filled), '.').append("] ").append(tail);
  return line;
}

void Progress::Update(size_t done, const std::string& note) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (tty_) {
    if (done < total_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
    std::fprintf(stderr, "\r%s\033[K",
                 Line(done, total_, elapsed, unit_, true, cap_, note).c_str());
    return;
  }
  const int tenth = total_ ? int(10 * std::min<size_t>(done, total_) / total_) : 10;
  if (tenth <= last_tenth_) return;
  last_tenth_ = tenth;
  std::fprintf(stderr, "%s\n", Line(done, total_, elapsed, unit_, false, cap_, note).c_str());
}

void Progress::Finish() {
  if (tty_ && !finished_) std::fprintf(stderr, "\n");
  finished_ = true;
}

}  // namespace ceilsim::cli
