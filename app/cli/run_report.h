#pragma once
// Localization and landmark scoring added to `ceilsim run`'s metrics and summary.
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sim/simulation.h"
#include "cli/json.h"

namespace ceilsim::cli {

// The figures every run's metrics.json opens with (`ceilsim run`, and Python's metrics()).
struct RunFigures {
  Simulation::MapScore score;
  MapStatistics stats;
  double render_ms = 0, backproject_ms = 0, localize_ms = 0, insert_ms = 0, step_ms = 0;  // medians
  double target_ms = 0, scoring_ms = 0;  // medians: of insert the ICP target; after the step
  double map_insert_ms = 0;              // median: the robot map's share of insert_ms
  int refused = 0;                       // registrations the guard refused
};
RunFigures MeasureRun(const Simulation& sim);
// metrics.json from "scenario" to "interrupted" (a signal stopped the run).
JsonObject RunMetricsHead(const Simulation& sim, const RunFigures& f, double wall_s,
                          bool interrupted);
void AddRunReport(const Simulation& sim, JsonObject* metrics);
void PrintRunReport(const Simulation& sim);
}  // namespace ceilsim::cli
