#pragma once
// `ceilsim sweep collect`: every run's metrics.json (or failed.json) read into one table
// (results.csv: a row a run), the statistics over seeds for each setting (summary.csv) and the
// plots (each numeric metric against each varied key).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ceilsim/sweep/sweep_plan.h"
#include "ceilsim/sweep/sweep_plot.h"

namespace ceilsim::sweep {

struct RunResult {
  SweepRun run;
  RunState state = RunState::kPending;
  int exit_code = 0;    // of a failed run (128 + signal when it was killed)
  std::string message;  // of a failed run
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();  // of a done run
};

// Throws InputError naming the file when a metrics.json or failed.json does not parse.
std::vector<RunResult> ReadResults(const std::string& dir, const SweepPlan& plan);

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
// RFC 4180: fields with a comma, quote or line break are quoted, quotes doubled.
std::string ToCsv(const Table& t);

// Metric names over all done runs in first-seen order, without those the table's own columns
// already hold (run, world, seed, status, exit_code, the varied keys).
std::vector<std::string> MetricNames(const SweepPlan& plan, const std::vector<RunResult>& r);
// A row a run: run, world, seed, each varied key, status, exit_code, each metric (numbers as
// their shortest round-trip text: the same double as in metrics.json; null/missing: empty).
Table ResultsTable(const SweepPlan& plan, const std::vector<RunResult>& results);

// One setting (world + varied values) and one numeric metric over the setting's done runs
// (its seeds): count, mean, sample standard deviation (n - 1; NaN below 2 runs), min, max.
struct SummaryRow {
  std::string world;
  std::vector<std::string> values;
  std::string metric;
  int n = 0;
  double mean = 0, std = 0, min = 0, max = 0;
};
std::vector<SummaryRow> Summarize(const SweepPlan& plan, const std::vector<RunResult>& results);
Table SummaryTable(const SweepPlan& plan, const std::vector<SummaryRow>& rows);

// The shortest text that reads back as the same double ("" for NaN).
std::string FormatNumber(double v);

// A plot per numeric metric and varied key (and "world" when there are several): a dot per
// done run, a series per combination of the other keys and world, its mean line over seeds.
struct NamedPlot {
  std::string metric, key;
  PlotData data;
};
std::vector<NamedPlot> MakePlots(const SweepPlan& plan, const std::vector<RunResult>& results);

}  // namespace ceilsim::sweep
