#include "ceilsim/sweep/sweep_plan.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "ceilsim/core/error.h"
#include "ceilsim/sweep/atomic_file.h"

namespace ceilsim::sweep {

using Json = nlohmann::ordered_json;

std::string PlanToJson(const SweepPlan& plan) {
  Json j;
  j["format"] = 1;
  j["verb"] = plan.verb;
  j["spec"] = plan.spec;
  j["keys"] = plan.keys;
  j["runs"] = Json::array();
  for (const SweepRun& r : plan.runs) {
    Json v = Json::object();
    for (const auto& [k, x] : r.values) v[k] = x;
    j["runs"].push_back({{"id", r.id},
                         {"world", r.world},
                         {"seed", r.seed},
                         {"values", v},
                         {"command", r.command}});
  }
  return j.dump(1) + "\n";
}

SweepPlan PlanFromJson(const std::string& text, const std::string& where) {
  SweepPlan p;
  try {
    const Json j = Json::parse(text);
    p.verb = j.at("verb").get<std::string>();
    p.spec = j.at("spec").get<std::string>();
    p.keys = j.at("keys").get<std::vector<std::string>>();
    for (const Json& r : j.at("runs")) {
      SweepRun run;
      run.index = int(p.runs.size());
      run.id = r.at("id").get<std::string>();
      run.world = r.at("world").get<std::string>();
      run.seed = r.at("seed").get<uint64_t>();
      for (const auto& [k, v] : r.at("values").items())
        run.values.emplace_back(k, v.get<std::string>());
      run.command = r.at("command").get<std::vector<std::string>>();
      p.runs.push_back(std::move(run));
    }
  } catch (const Json::exception& e) {
    throw InputError(where + ": not a sweep plan (" + e.what() + ")");
  }
  return p;
}

SweepPlan LoadPlan(const std::string& dir) {
  std::string text;
  if (!ReadWholeFile(dir + "/plan.json", &text))
    throw InputError(dir + ": not a sweep folder (no plan.json; ceilsim sweep --spec S --out " +
                     dir + " makes one)");
  return PlanFromJson(text, dir + "/plan.json");
}

std::string RunDir(const std::string& dir, const SweepRun& run) { return dir + "/runs/" + run.id; }

RunState StateOf(const std::string& dir, const SweepRun& run) {
  const std::string d = RunDir(dir, run);
  if (std::filesystem::exists(d + "/metrics.json")) return RunState::kDone;
  if (std::filesystem::exists(d + "/failed.json")) return RunState::kFailed;
  return RunState::kPending;
}

}  // namespace ceilsim::sweep
