#pragma once
// Runs the built `ceilsim` (CEILSIM_BINARY) from a test: in the foreground with its exit code and
// output, or in the background to be stopped by a signal. Temp files are per process: CTest runs
// the cases of one file in parallel, one process each.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace ceilsim::testing {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

// The whole file ("" when it cannot be read).
inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline CliRun RunCeilsim(const std::string& args) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string tag = "ceilsim_cli." + std::to_string(::getpid());
  const std::string out = (dir / (tag + ".out")).string(), err = (dir / (tag + ".err")).string();
  const std::string cmd =
      std::string("'") + CEILSIM_BINARY + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// This test process's folder, made if missing: <tmp>/ceilsim_<test binary>.<pid>.
inline std::filesystem::path TestDir() {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() /
      ("ceilsim_" + std::string(program_invocation_short_name) + "." + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// Runs `ceilsim ARGS` through the shell (ARGS as a shell would split them) and returns its exit
// code (-1 when a signal ended it). Its stderr goes to TestDir()/stderr.txt and into *err, its
// stdout to TestDir()/stdout.txt and into *out when asked for, else to /dev/null.
inline int Ceilsim(const std::string& args, std::string* err = nullptr,
                   std::string* out = nullptr) {
  const std::string errfile = (TestDir() / "stderr.txt").string();
  const std::string outfile = out ? (TestDir() / "stdout.txt").string() : "/dev/null";
  const int rc = std::system(
      (std::string(CEILSIM_BINARY) + " " + args + " >" + outfile + " 2>" + errfile).c_str());
  if (err) *err = Slurp(errfile);
  if (out) *out = Slurp(outfile);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Starts `ceilsim ARGS...` in the background with its stdout and stderr sent to the given
// files; returns its pid, or -1 when fork failed.
inline pid_t StartCeilsim(const std::vector<std::string>& args,
                          const std::string& stdout_path = "/dev/null",
                          const std::string& stderr_path = "/dev/null") {
  // Everything the child needs is made before fork: after it, only async-signal-safe calls.
  std::vector<std::string> owned{CEILSIM_BINARY};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || ::dup2(out, STDOUT_FILENO) < 0 || ::dup2(err, STDERR_FILENO) < 0)
      ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Polls `done` every 50 ms until it holds or `timeout` passed; returns whether it held.
inline bool WaitUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (done()) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// Sends `signal` to a child started by StartCeilsim and waits for it; returns waitpid's status
// (-1 when kill or waitpid failed).
inline int SignalAndWait(pid_t pid, int signal = SIGTERM) {
  if (::kill(pid, signal) != 0) return -1;
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid, &status, 0);
  } while (r < 0 && errno == EINTR);
  return r == pid ? status : -1;
}

}  // namespace ceilsim::testing
