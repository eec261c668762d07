#include "cli/stop_signal.h"

namespace ceilsim::cli {

namespace {

volatile std::sig_atomic_t stop_signal = 0;

extern "C" void OnStopSignal(int sig) {
  stop_signal = sig;
  // The next one is not caught: a second Ctrl-C ends a verb that is slow to stop.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

void CatchStopSignals() {
  struct sigaction sa = {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool StopRequested() { return stop_signal != 0; }
int StopSignal() { return stop_signal; }

}  // namespace ceilsim::cli
