#pragma once
// Localization and landmark scoring added to `ceilsim run`'s metrics and summary.
#include "ceilsim/sim/simulation.h"
#include "cli/json.h"

namespace ceilsim::cli {
void AddRunReport(const Simulation& sim, JsonObject* metrics);
void PrintRunReport(const Simulation& sim);
}  // namespace ceilsim::cli
