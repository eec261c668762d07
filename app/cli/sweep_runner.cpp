#ifdef CEILSIM_HAS_SWEEP
#include "cli/sweep_runner.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/sweep/atomic_file.h"

namespace ceilsim::cli {
namespace {

namespace fs = std::filesystem;
using sweep::RunDir;
using sweep::SweepRun;

void AppendLine(const std::string& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
  const std::string l = line + "\n";
  const bool ok = ::write(fd, l.data(), l.size()) == ssize_t(l.size());
  ::close(fd);
  if (!ok) throw InputError(path + ": write failed");
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string HostName() {
  char h[256] = {0};
  ::gethostname(h, sizeof h - 1);
  return h;
}

// Forks the run's child: in the run's folder, stdout and stderr into log.txt, killed when this
// process dies (a killed sweep leaves no orphan that could finish a run a resumed sweep runs).
pid_t StartRun(const std::string& dir, const SweepRun& run, const std::string& exe) {
  const std::string d = RunDir(dir, run);
  fs::create_directories(d + "/out");
  fs::remove(d + "/out/metrics.json");  // a stale one from an interrupted attempt never counts
  AppendLine(d + "/attempts.txt",
             "start " + UtcNow() + " host " + HostName() + " pid " + std::to_string(::getpid()));
  std::vector<std::string> args = {exe};
  args.insert(args.end(), run.command.begin(), run.command.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(111);
    if (::chdir(d.c_str()) != 0) ::_exit(112);
    const int log = ::open("log.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDONLY);
    if (log < 0 || null < 0) ::_exit(113);
    ::dup2(null, 0);
    ::dup2(log, 1);
    ::dup2(log, 2);
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "ceilsim sweep: cannot run %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  return pid;
}

std::vector<std::string> LogTail(const std::string& path, size_t lines) {
  std::string text;
  sweep::ReadWholeFile(path, &text);
  std::vector<std::string> all;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(pos, end - pos);
    const size_t cr = l.rfind('\r');  // progress bars: keep what was drawn last
    if (cr != std::string::npos) l = l.substr(cr + 1);
    if (!l.empty()) all.push_back(l);
    pos = end + 1;
  }
  if (all.size() > lines) all.erase(all.begin(), all.end() - long(lines));
  return all;
}

struct Outcome {
  bool done = false;
  int exit_code = 0;
  std::string message;
};

// After the child ended: done (metrics.json written atomically) or failed (failed.json).
Outcome FinishRun(const std::string& dir, const SweepRun& run, int status) {
  const std::string d = RunDir(dir, run);
  Outcome o;
  int signal = 0;
  if (WIFEXITED(status)) {
    o.exit_code = WEXITSTATUS(status);
  } else {
    signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    o.exit_code = 128 + signal;
  }
  const std::vector<std::string> tail = LogTail(d + "/log.txt", 20);
  if (o.exit_code == 0) {
    std::string text;
    if (!sweep::ReadWholeFile(d + "/out/metrics.json", &text)) {
      o.message = "exited 0 but wrote no out/metrics.json";
    } else if (!nlohmann::json::accept(text) || !nlohmann::json::parse(text).is_object()) {
      o.message = "exited 0 but out/metrics.json is not a JSON object";
    } else {
      // Flushed, then renamed into place: one atomic step, so the folder holds either
      // out/metrics.json (not done) or metrics.json (done), never a partial one.
      const int fd = ::open((d + "/out/metrics.json").c_str(), O_RDONLY | O_CLOEXEC);
      if (fd >= 0) ::fsync(fd), ::close(fd);
      if (std::rename((d + "/out/metrics.json").c_str(), (d + "/metrics.json").c_str()) != 0)
        throw std::runtime_error(d + "/metrics.json: cannot rename into place (" +
                                 std::strerror(errno) + ")");
      fs::remove(d + "/failed.json");
      AppendLine(d + "/attempts.txt", "end " + UtcNow() + " exit 0 done");
      o.done = true;
      return o;
    }
    o.exit_code = 1;
  } else if (signal) {
    o.message = "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  } else {
    o.message = tail.empty() ? "exit code " + std::to_string(o.exit_code) : tail.back();
  }
  nlohmann::ordered_json f;
  f["exit_code"] = o.exit_code;
  f["signal"] = signal;
  f["message"] = o.message;
  f["log_tail"] = tail;
  f["command"] = run.command;
  WriteFileAtomically(d + "/failed.json", f.dump(1) + "\n");
  AppendLine(d + "/attempts.txt",
             "end " + UtcNow() + " exit " + std::to_string(o.exit_code) + " failed");
  return o;
}

std::string Describe(const SweepRun& r) {
  std::string s = "seed " + std::to_string(r.seed);
  for (const auto& [k, v] : r.values) s += ", " + k + " = " + v;
  return s;
}

}  // namespace

std::string SelfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot read /proc/self/exe: " + ec.message());
  return p.string();
}

int RunLocalSweep(const std::string& dir, const sweep::SweepPlan& plan, int jobs) {
  const std::string exe = SelfExecutable();
  // One local runner per folder: two would run the same runs. The lock dies with the process.
  const int lock = ::open((dir + "/local.lock").c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX | LOCK_NB) != 0) {
    std::string pid;
    sweep::ReadWholeFile(dir + "/local.pid", &pid);
    while (!pid.empty() && pid.back() == '\n') pid.pop_back();
    throw InputError("--out " + dir + ": another sweep runs in this folder (pid " + pid + ")");
  }
  std::vector<const SweepRun*> todo;
  for (const SweepRun& r : plan.runs)
    if (sweep::StateOf(dir, r) != sweep::RunState::kDone) todo.push_back(&r);
  const size_t earlier = plan.runs.size() - todo.size();
  std::printf("ceilsim sweep: %s: %zu runs (%s), %zu done earlier, %zu to run, %d at a time\n",
              dir.c_str(), plan.runs.size(), plan.verb.c_str(), earlier, todo.size(), jobs);
  std::fflush(stdout);
  WriteFileAtomically(dir + "/local.pid", std::to_string(::getpid()) + "\n");
  std::map<pid_t, std::pair<const SweepRun*, std::chrono::steady_clock::time_point>> active;
  size_t next = 0, finished = 0;
  int failed = 0;
  while (next < todo.size() || !active.empty()) {
    while (int(active.size()) < jobs && next < todo.size()) {
      const SweepRun* r = todo[next++];
      active[StartRun(dir, *r, exe)] = {r, std::chrono::steady_clock::now()};
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = active.find(pid);
    if (it == active.end()) continue;
    const SweepRun& r = *it->second.first;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    active.erase(it);
    const Outcome o = FinishRun(dir, r, status);
    ++finished;
    failed += !o.done;
    if (o.done)
      std::printf("  [%zu/%zu] run %s done in %.1f s (%s)\n", finished, todo.size(), r.id.c_str(),
                  s, Describe(r).c_str());
    else
      std::printf("  [%zu/%zu] run %s FAILED, exit %d: %s (%s; log: %s/log.txt)\n", finished,
                  todo.size(), r.id.c_str(), o.exit_code, o.message.c_str(), Describe(r).c_str(),
                  RunDir(dir, r).c_str());
    std::fflush(stdout);
  }
  std::printf("ceilsim sweep: %zu runs: %zu done, %d failed\n", plan.runs.size(),
              plan.runs.size() - size_t(failed), failed);
  return failed ? 1 : 0;
}

int RunOneTask(const std::string& dir, const sweep::SweepPlan& plan, int index) {
  if (index < 0 || index >= int(plan.runs.size()))
    throw InputError("--run " + std::to_string(index) + ": the sweep has runs 0.." +
                     std::to_string(plan.runs.size() - 1));
  const SweepRun& r = plan.runs[size_t(index)];
  if (sweep::StateOf(dir, r) == sweep::RunState::kDone) {
    std::printf("run %s is done already\n", r.id.c_str());
    return 0;
  }
  const pid_t pid = StartRun(dir, r, SelfExecutable());
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  const Outcome o = FinishRun(dir, r, status);
  std::printf("run %s %s%s\n", r.id.c_str(), o.done ? "done" : "FAILED: ", o.message.c_str());
  return o.done ? 0 : 1;
}

}  // namespace ceilsim::cli
#endif  // CEILSIM_HAS_SWEEP
