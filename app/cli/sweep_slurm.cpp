// Slurm back end of `ceilsim sweep` and `ceilsim sweep status`: one job array, a task a run,
// each task `ceilsim sweep task DIR --run I` on the shared filesystem (docs/sweeps.md).
#ifdef CEILSIM_HAS_SWEEP
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/sweep/atomic_file.h"
#include "cli/sweep_runner.h"

namespace ceilsim::cli {
namespace {

namespace fs = std::filesystem;
using sweep::RunState;

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a command; its stdout into *out (stderr to ours unless quiet). Returns the exit code,
// 127 when it cannot run.
int Capture(const std::vector<std::string>& argv, std::string* out, bool quiet = false) {
  std::string cmd;
  for (const std::string& a : argv) {
    if (!cmd.empty()) cmd += ' ';
    cmd += Quote(a);
  }
  if (quiet) cmd += " 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return 127;
  char buf[4096];
  size_t n;
  out->clear();
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out->append(buf, n);
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128;
}

// "0-3,5,7-9" for sorted indices.
std::string Ranges(const std::vector<int>& v) {
  std::string s;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (!s.empty()) s += ',';
    s += std::to_string(v[i]);
    if (j > i) s += '-' + std::to_string(v[j]);
    i = j + 1;
  }
  return s;
}

int MaxArraySize() {
  std::string out;
  if (Capture({"scontrol", "show", "config"}, &out, true) != 0) return 1001;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("MaxArraySize", 0) == 0) {
      const size_t eq = line.find('=');
      if (eq != std::string::npos) return std::max(1, std::atoi(line.c_str() + eq + 1));
    }
  return 1001;
}

struct Submitted {
  std::string job;
  int offset = 0;
};
std::vector<Submitted> ReadJobs(const std::string& dir) {
  std::vector<Submitted> v;
  std::ifstream in(dir + "/slurm/jobs.txt");
  Submitted s;
  while (in >> s.job >> s.offset) v.push_back(s);
  return v;
}

// Run index -> Slurm state (PENDING, RUNNING, ...) of the sweep's tasks still in the queue.
// Returns false when squeue cannot be asked.
bool QueueStates(const std::string& dir, std::map<int, std::string>* states) {
  const std::vector<Submitted> jobs = ReadJobs(dir);
  if (jobs.empty()) return true;
  std::map<std::string, int> offset;
  std::string ids;
  for (const Submitted& s : jobs) {
    offset[s.job] = s.offset;
    if (!ids.empty()) ids += ',';
    ids += s.job;
  }
  std::string out;
  // %F array job id, %K array task id, %T state; -r: one line per task, pending ones too;
  // -t: the states in which a task has no result yet (with -j squeue would list ended ones).
  const std::string live = "pending,configuring,running,suspended,completing";
  if (Capture({"squeue", "-h", "-r", "-t", live, "-j", ids, "-o", "%F %K %T"}, &out, true) != 0) {
    // squeue refuses job ids the controller has forgotten: ask one by one.
    out.clear();
    for (const Submitted& s : jobs) {
      std::string o;
      if (Capture({"squeue", "-h", "-r", "-t", live, "-j", s.job, "-o", "%F %K %T"}, &o, true) == 0)
        out += o;
    }
    std::string o;
    if (out.empty() && Capture({"squeue", "-h", "-o", "%F"}, &o, true) != 0) return false;
  }
  std::istringstream in(out);
  std::string job, task, state;
  while (in >> job >> task >> state) {
    if (!offset.count(job)) continue;
    char* end = nullptr;
    const long t = std::strtol(task.c_str(), &end, 10);
    if (*end) continue;  // "N/A": not an array task
    (*states)[offset[job] + int(t)] = state;
  }
  return true;
}

// Run index -> the accounting's final state of its task (TIMEOUT, OUT_OF_MEMORY, NODE_FAIL,
// ...), where the cluster keeps accounting; empty otherwise.
std::map<int, std::string> AccountingStates(const std::string& dir) {
  std::map<int, std::string> states;
  for (const Submitted& s : ReadJobs(dir)) {
    std::string out;
    if (Capture({"sacct", "-n", "-P", "-X", "-j", s.job, "-o", "JobID,State"}, &out, true) != 0)
      return states;  // "Slurm accounting storage is disabled"
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      const size_t u = line.find('_'), bar = line.find('|');
      if (u == std::string::npos || bar == std::string::npos || line.substr(0, u) != s.job)
        continue;
      char* end = nullptr;
      const long t = std::strtol(line.c_str() + u + 1, &end, 10);
      if (end != line.c_str() + bar) continue;  // "12_[3-5]": not started yet
      states[s.offset + int(t)] = line.substr(bar + 1);
    }
  }
  return states;
}

}  // namespace

int SubmitSlurmSweep(const std::string& dir, const sweep::SweepPlan& plan, const SlurmOptions& o) {
  // Runs still queued or running from an earlier submission are not submitted again.
  std::map<int, std::string> queued;
  if (!QueueStates(dir, &queued)) throw std::runtime_error("squeue failed: is SLURM_CONF set?");
  std::vector<int> todo;
  for (const sweep::SweepRun& r : plan.runs)
    if (sweep::StateOf(dir, r) != RunState::kDone && !queued.count(r.index))
      todo.push_back(r.index);
  if (todo.empty() && !queued.empty()) {
    std::printf("ceilsim sweep: %s: the %zu runs not done are queued or running already\n",
                dir.c_str(), queued.size());
    return 0;
  }
  if (todo.empty()) {
    std::printf("ceilsim sweep: %s: all %zu runs are done; nothing to submit\n", dir.c_str(),
                plan.runs.size());
    return 0;
  }
  const std::string abs = fs::absolute(dir).lexically_normal().string();
  if (abs.rfind("/tmp/", 0) == 0)
    std::fprintf(stderr,
                 "ceilsim sweep: warning: %s is under /tmp; on a cluster the sweep folder and "
                 "the binary must be on a filesystem every node shares\n",
                 abs.c_str());
  const std::string exe = SelfExecutable();
  fs::create_directories(abs + "/slurm");
  int submission = 0;
  while (fs::exists(abs + "/slurm/sweep_" + std::to_string(submission) + "_0.sbatch")) ++submission;
  const int max_array = MaxArraySize();    // task ids must be < MaxArraySize
  std::map<int, std::vector<int>> chunks;  // offset -> task ids
  for (int i : todo) chunks[i / max_array * max_array].push_back(i % max_array);
  int k = 0;
  for (const auto& [offset, tasks] : chunks) {
    const std::string script =
        abs + "/slurm/sweep_" + std::to_string(submission) + "_" + std::to_string(k++) + ".sbatch";
    std::string array = Ranges(tasks);
    if (o.max_running > 0) array.append(1, '%').append(std::to_string(o.max_running));
    std::string s = "#!/bin/bash\n# ceilsim sweep " + abs + ": runs " + std::to_string(offset) +
                    " + task id (docs/sweeps.md). The sweep folder and " +
                    "the binary must be on a filesystem every node shares.\n";
    s += "#SBATCH --job-name=ceilsim-sweep\n#SBATCH --array=" + array + "\n";
    s += "#SBATCH --output=" + abs + "/slurm/task_%A_%a.out\n";
    if (o.cpus_per_task > 0)
      s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
    if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
    if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
    s += "exec " + Quote(exe) + " sweep task " + Quote(abs) + " --run $((SLURM_ARRAY_TASK_ID + " +
         std::to_string(offset) + "))\n";
    WriteFileAtomically(script, s);
    fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add);
    std::string out;
    const int rc = Capture({"sbatch", "--parsable", script}, &out);
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    const std::string job = out.substr(0, out.find(';'));  // "id;cluster" on federations
    if (rc != 0 || job.empty())
      throw std::runtime_error("sbatch " + script + " failed (exit " + std::to_string(rc) +
                               "): is Slurm installed and SLURM_CONF set?");
    std::ofstream(abs + "/slurm/jobs.txt", std::ios::app) << job << " " << offset << "\n";
    std::printf("ceilsim sweep: submitted job array %s (%zu tasks, --array=%s): %s\n", job.c_str(),
                tasks.size(), array.c_str(), script.c_str());
  }
  std::fflush(stdout);
  if (!o.wait) return 0;
  for (;;) {  // until none of the sweep's tasks is queued or running
    std::map<int, std::string> states;
    if (!QueueStates(abs, &states)) throw std::runtime_error("squeue failed while waiting");
    if (states.empty()) break;
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  int failed = 0, done = 0;
  for (const sweep::SweepRun& r : plan.runs) {
    const RunState s = sweep::StateOf(abs, r);
    done += s == RunState::kDone;
    failed += s != RunState::kDone;
  }
  std::printf("ceilsim sweep: %zu runs: %d done, %d failed or lost\n", plan.runs.size(), done,
              failed);
  return failed ? 1 : 0;
}

int PrintSweepStatus(const std::string& dir) {
  const sweep::SweepPlan plan = sweep::LoadPlan(dir);
  std::map<int, std::string> queue;
  const bool submitted = !ReadJobs(dir).empty();
  const bool asked = QueueStates(dir, &queue);
  const std::map<int, std::string> accounting =
      submitted ? AccountingStates(dir) : std::map<int, std::string>();
  // A local sweep in progress: its pid is alive and a run's last attempt has not ended.
  bool local_alive = false;
  {
    std::string pid;
    if (sweep::ReadWholeFile(dir + "/local.pid", &pid) && std::atoi(pid.c_str()) > 0)
      local_alive = ::kill(std::atoi(pid.c_str()), 0) == 0;
  }
  int done = 0, failed = 0, running = 0, pending = 0, lost = 0;
  std::vector<std::string> notes;
  for (const sweep::SweepRun& r : plan.runs) {
    const std::string d = sweep::RunDir(dir, r);
    const RunState s = sweep::StateOf(dir, r);
    const auto q = queue.find(r.index);
    std::string attempts;
    sweep::ReadWholeFile(d + "/attempts.txt", &attempts);
    const size_t last = attempts.rfind("start ");
    const bool started =
        last != std::string::npos && attempts.find("end ", last) == std::string::npos;
    if (q != queue.end() && (q->second == "PENDING" || q->second == "CONFIGURING")) {
      ++pending;
    } else if (q != queue.end()) {
      ++running;
    } else if (s == RunState::kDone) {
      ++done;
    } else if (s == RunState::kFailed) {
      ++failed;
      std::string text;
      sweep::ReadWholeFile(d + "/failed.json", &text);
      std::string msg;
      int code = 0;
      if (nlohmann::json::accept(text)) {
        const auto j = nlohmann::json::parse(text);
        msg = j.value("message", "");
        code = j.value("exit_code", 0);
      }
      notes.push_back("  failed  " + r.id + " (exit " + std::to_string(code) + "): " + msg);
    } else if (started && local_alive) {
      ++running;
    } else if (started || (submitted && asked)) {
      // A task that ended without a result (time limit, memory, node failure) or a local
      // sweep that was killed: the end of its log says why.
      ++lost;
      const auto acc = accounting.find(r.index);
      std::string note = "  no result " + r.id + ": ended without metrics.json or failed.json";
      if (acc != accounting.end()) note += " (Slurm: " + acc->second + ")";
      note += "; see " + d + "/log.txt";
      if (submitted) note += " and " + dir + "/slurm/task_*_*.out";
      notes.push_back(note);
    } else {
      ++pending;
    }
  }
  std::printf("%s: %zu runs (%s): %d done, %d failed, %d running, %d pending", dir.c_str(),
              plan.runs.size(), plan.verb.c_str(), done, failed, running, pending);
  if (lost) std::printf(", %d without result", lost);
  std::printf("%s\n", submitted && !asked ? " (squeue unavailable: from the folders)" : "");
  for (const std::string& n : notes) std::printf("%s\n", n.c_str());
  return 0;
}

}  // namespace ceilsim::cli
#endif  // CEILSIM_HAS_SWEEP
