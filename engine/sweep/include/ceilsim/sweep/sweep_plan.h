#pragma once
// The plan a sweep folder keeps (DIR/plan.json): the verb, the varied keys and every run with
// its world, seed, values and command. Status, collect and Slurm tasks read it, not the spec,
// so a sweep folder stands on its own. Layout: DIR/runs/<id>/{scenario.yaml, log.txt,
// attempts.txt, out/, metrics.json | failed.json}.
#include <string>
#include <vector>

#include "ceilsim/sweep/sweep_spec.h"

namespace ceilsim::sweep {

struct SweepPlan {
  std::string verb;
  std::string spec;  // the spec file it came from
  std::vector<std::string> keys;
  std::vector<SweepRun> runs;  // scenario_yaml is not stored: it is the run's scenario.yaml
};

std::string PlanToJson(const SweepPlan& plan);
// Throws InputError naming `where` when the text is not a plan.
SweepPlan PlanFromJson(const std::string& text, const std::string& where);
// DIR/plan.json; throws InputError when DIR is not a sweep folder.
SweepPlan LoadPlan(const std::string& dir);

std::string RunDir(const std::string& dir, const SweepRun& run);

enum class RunState { kPending, kDone, kFailed };
// From the run's folder: metrics.json = done, failed.json (and no metrics) = failed.
RunState StateOf(const std::string& dir, const SweepRun& run);

}  // namespace ceilsim::sweep
