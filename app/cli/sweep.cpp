// ceilsim sweep: a scenario x worlds x seeds x values, run here (N processes) or as a Slurm job
// array, resumable; `sweep status DIR`, `sweep collect DIR` (docs/sweeps.md).
#ifdef CEILSIM_HAS_SWEEP
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/sweep/atomic_file.h"
#include "ceilsim/sweep/sweep_plan.h"
#include "ceilsim/sweep/sweep_report.h"
#include "ceilsim/sweep/sweep_results.h"
#include "ceilsim/sweep/sweep_spec.h"
#include "cli/sweep_runner.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

namespace fs = std::filesystem;

// The verb's own command line parser accepts the run's arguments (nothing runs).
void CheckVerbArguments(const std::string& spec, const sweep::SweepRun& run) {
  for (Verb& v : Verbs()) {
    if (v.name != run.command.front()) continue;
    CLI::App app{v.description, v.name};
    // The returned body owns the variables the options write to: keep it while parsing.
    const std::function<int()> body = v.setup(app);
    std::vector<std::string> args(run.command.begin() + 1, run.command.end());
    std::reverse(args.begin(), args.end());  // CLI11 takes them last first
    try {
      app.parse(args);
    } catch (const CLI::ParseError& e) {
      throw InputError(spec + ".args: ceilsim " + v.name + " refuses them: " + e.what());
    }
    return;
  }
  throw InputError(spec + ".verb: '" + run.command.front() + "' is not in this build");
}

// Validates the spec and every run, then makes (or checks, when resuming) the sweep folder:
// DIR/{spec.yaml, plan.json, runs/<id>/scenario.yaml}.
sweep::SweepPlan Prepare(const std::string& spec_path, const std::string& dir) {
  const sweep::SweepSpec spec = sweep::LoadSweepSpec(spec_path);
  sweep::SweepPlan plan;
  plan.verb = spec.verb;
  plan.spec = fs::absolute(spec_path).lexically_normal().string();
  plan.keys = spec.Keys();
  plan.runs = sweep::ExpandRuns(spec);  // every scenario checked by ParseScenario
  for (const sweep::SweepRun& r : plan.runs) CheckVerbArguments(spec_path, r);
  std::string old;
  if (sweep::ReadWholeFile(dir + "/plan.json", &old)) {
    sweep::SweepPlan before = sweep::PlanFromJson(old, dir + "/plan.json");
    before.spec = plan.spec;  // the same sweep may be resumed from another path
    if (sweep::PlanToJson(before) != sweep::PlanToJson(plan))
      throw InputError("--out " + dir + " holds a different sweep (its plan.json differs from " +
                       spec_path + "'s runs); resume it with its own spec or use another --out");
  }
  std::error_code ec;
  fs::create_directories(dir + "/runs", ec);
  if (ec) throw InputError("--out: cannot create '" + dir + "/runs' (" + ec.message() + ")");
  for (const sweep::SweepRun& r : plan.runs) {
    const std::string d = sweep::RunDir(dir, r);
    std::string text;
    if (sweep::ReadWholeFile(d + "/scenario.yaml", &text)) {
      if (text != r.scenario_yaml)
        throw InputError("--out " + dir + ": run " + r.id +
                         "'s scenario.yaml differs from the spec's (did the base change?); use "
                         "another --out");
      continue;
    }
    fs::create_directories(d);
    WriteFileAtomically(d + "/scenario.yaml", r.scenario_yaml);
  }
  std::string spec_text;
  sweep::ReadWholeFile(spec_path, &spec_text);
  WriteFileAtomically(dir + "/spec.yaml", spec_text);
  WriteFileAtomically(dir + "/plan.json", sweep::PlanToJson(plan));
  return plan;
}

std::string FileName(const std::string& s) {
  std::string f;
  for (char c : s) f += (std::isalnum((unsigned char)c) || c == '.' || c == '-') ? c : '_';
  return f;
}

int Collect(const std::string& dir) {
  const sweep::SweepPlan plan = sweep::LoadPlan(dir);
  const std::vector<sweep::RunResult> results = sweep::ReadResults(dir, plan);
  const sweep::Table table = sweep::ResultsTable(plan, results);
  const sweep::Table summary = sweep::SummaryTable(plan, sweep::Summarize(plan, results));
  WriteFileAtomically(dir + "/results.csv", sweep::ToCsv(table));
  WriteFileAtomically(dir + "/summary.csv", sweep::ToCsv(summary));
  fs::create_directories(dir + "/plots");
  std::vector<sweep::ReportImage> images;
  for (const sweep::NamedPlot& p : sweep::MakePlots(plan, results)) {
    const std::string png = sweep::EncodePng(sweep::DrawPlot(p.data));
    WriteFileAtomically(dir + "/plots/" + FileName(p.metric) + "__" + FileName(p.key) + ".png",
                        png);
    images.push_back({p.data.title, png});
  }
  WriteFileAtomically(dir + "/report.html",
                      sweep::ReportHtml("ceilsim sweep " + plan.spec + " (" + plan.verb + ")",
                                        summary, table, images));
  int done = 0;
  for (const sweep::RunResult& r : results) done += r.state == sweep::RunState::kDone;
  std::printf(
      "ceilsim sweep collect: %s: %d of %zu runs done; wrote results.csv, summary.csv, "
      "report.html and %zu plots in plots/\n",
      dir.c_str(), done, results.size(), images.size());
  return 0;
}

const VerbRegistration kSweep{
    {"sweep",
     [](CLI::App& sub) {
       auto spec = std::make_shared<std::string>();
       auto out = std::make_shared<std::string>();
       auto jobs = std::make_shared<int>(0);
       auto slurm = std::make_shared<bool>(false);
       auto so = std::make_shared<SlurmOptions>();
       sub.add_option("--spec", *spec, "Sweep spec YAML (docs/sweeps.md)");
       sub.add_option("--out", *out, "Sweep folder (resumed when it holds the same sweep)");
       sub.add_option("--jobs", *jobs,
                      "Runs at a time (default: the cores); with --slurm the array's %N cap");
       sub.add_flag("--slurm", *slurm, "Submit one Slurm job array instead of running here");
       sub.add_option("--partition", so->partition, "Slurm partition");
       sub.add_option("--time", so->time, "Slurm time limit per run (e.g. 30, 1:00:00)");
       sub.add_option("--cpus-per-task", so->cpus_per_task, "Slurm CPUs per run");
       sub.add_flag("--wait", so->wait,
                    "With --slurm: wait for the array, exit like a local sweep");
       sub.require_subcommand(0, 1);
       auto dir = std::make_shared<std::string>();
       auto index = std::make_shared<int>(-1);
       CLI::App* status = sub.add_subcommand("status", "pending / running / done / failed runs");
       status->add_option("DIR", *dir, "Sweep folder")->required();
       CLI::App* collect =
           sub.add_subcommand("collect", "results.csv, summary.csv, plots/*.png, report.html");
       collect->add_option("DIR", *dir, "Sweep folder")->required();
       CLI::App* task = sub.add_subcommand("task", "Run one run of a sweep (a Slurm array task)");
       task->add_option("DIR", *dir, "Sweep folder")->required();
       task->add_option("--run", *index, "Run index")->required();
       return [=]() -> int {
         if (status->parsed()) return PrintSweepStatus(*dir);
         if (collect->parsed()) return Collect(*dir);
         if (task->parsed()) return RunOneTask(*dir, sweep::LoadPlan(*dir), *index);
         if (spec->empty()) throw InputError("--spec: a sweep spec is required (docs/sweeps.md)");
         if (out->empty()) throw InputError("--out: a sweep folder is required");
         if (*jobs < 0) throw InputError("--jobs " + std::to_string(*jobs) + " must be >= 1");
         if (so->cpus_per_task < 0)
           throw InputError("--cpus-per-task " + std::to_string(so->cpus_per_task) +
                            " must be >= 1");
         if (!*slurm &&
             (!so->partition.empty() || !so->time.empty() || so->cpus_per_task || so->wait))
           throw InputError("--partition, --time, --cpus-per-task and --wait need --slurm");
         const sweep::SweepPlan plan = Prepare(*spec, *out);
         if (*slurm) {
           so->max_running = *jobs;
           return SubmitSlurmSweep(*out, plan, *so);
         }
         const int n = *jobs > 0 ? *jobs : int(std::max(1u, std::thread::hardware_concurrency()));
         return RunLocalSweep(*out, plan, n);
       };
     },
     "Parameter sweep: scenario x worlds x seeds x values, here or on Slurm; status, collect"}};

}  // namespace
}  // namespace ceilsim::cli
#endif  // CEILSIM_HAS_SWEEP
