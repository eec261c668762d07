#pragma once
// Ctrl-C (SIGINT) and SIGTERM for the long verbs (run, explore, relocalize-bench): the first
// asks the verb to stop after the frame in hand and write what is done; a second ends the
// process at once (the default action). Outputs are written atomically (core/atomic_file.h),
// so either way no half-written file is left.
#include <signal.h>

#include <csignal>

namespace ceilsim::cli {

// Installs the handlers (idempotent).
void CatchStopSignals();
// True once SIGINT or SIGTERM arrived.
bool StopRequested();
// The signal that asked to stop (0 if none); exit code 128 + it is the shell's convention.
int StopSignal();

}  // namespace ceilsim::cli
