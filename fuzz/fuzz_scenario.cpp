// Scenario YAML (ParseScenario); a scenario it reads is written (ScenarioToYaml) and must read
// back to the same YAML.
#include <cstdlib>

#include "ceilsim/core/error.h"
#include "ceilsim/sim/scenario.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ceilsim;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string source = (fuzz::ScratchDir() / "scenario.yaml").string();
  Scenario s;
  try {
    s = ParseScenario(text, source);
  } catch (const InputError&) {
    return 0;
  }
  const std::string yaml = ScenarioToYaml(s);
  try {
    if (ScenarioToYaml(ParseScenario(yaml, source)) != yaml) std::abort();
  } catch (const InputError&) {
    std::abort();  // what ScenarioToYaml wrote, ParseScenario must read
  }
  return 0;
}
