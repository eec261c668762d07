#pragma once
// Runs of a sweep as child processes of this same executable (docs/sweeps.md): each run is
// `ceilsim <verb> --scenario scenario.yaml --out out ...` in its own folder, so a crash in
// one cannot take the sweep down. A run is done when its metrics.json exists: it is written
// atomically from out/metrics.json after the child exited 0; any other end writes
// failed.json (exit code, message, the end of the log). Local sweeps keep N children at a time;
// a Slurm array task runs one (`ceilsim sweep task`).
#include <string>

#include "ceilsim/sweep/sweep_plan.h"

namespace ceilsim::cli {

// The absolute path of the running executable (/proc/self/exe).
std::string SelfExecutable();

// Runs every run of the plan that is not done, `jobs` at a time. Returns 0 when every run is
// done, 1 when any failed.
int RunLocalSweep(const std::string& dir, const sweep::SweepPlan& plan, int jobs);

// Runs one run (a Slurm array task) unless it is done; returns 0 when it is done.
int RunOneTask(const std::string& dir, const sweep::SweepPlan& plan, int index);

// Prints "N runs: a done, b failed, c running, d pending" and the failed runs' messages;
// running / pending come from squeue for a submitted sweep, else from the folders.
int PrintSweepStatus(const std::string& dir);

struct SlurmOptions {
  std::string partition, time;
  int cpus_per_task = 0;  // 0: Slurm's default
  int max_running = 0;    // the array's %N cap; 0: none
  bool wait = false;      // wait for the array and report like a local sweep
};
// Writes DIR/slurm/sweep_<n>_<k>.sbatch for the runs not done (one job array, split only
// where the cluster's MaxArraySize demands) and submits it with sbatch.
int SubmitSlurmSweep(const std::string& dir, const sweep::SweepPlan& plan, const SlurmOptions& o);

}  // namespace ceilsim::cli
