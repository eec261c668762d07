#pragma once
// A world YAML and its images from one input: the first part is the YAML, each further part
// (after a line "--8<--") the next image file the loader asks for, whatever its name.
#include <optional>

#include "ceilsim/core/error.h"
#include "ceilsim/world/world_loader.h"
#include "fuzz_input.h"

namespace ceilsim::fuzz {

inline void LoadWorldParts(const uint8_t* data, size_t size) {
  const std::vector<std::string> parts = SplitParts(data, size);
  size_t next = 1;
  const FileReader read = [&](const std::string&) -> std::optional<std::vector<uint8_t>> {
    if (next >= parts.size()) return std::nullopt;
    const std::string& p = parts[next++];
    return std::vector<uint8_t>(p.begin(), p.end());
  };
  try {
    const World w = LoadWorldFromText(parts[0], "fuzz.yaml", read);
    (void)w.FreeArea();
  } catch (const InputError&) {
  }
}

}  // namespace ceilsim::fuzz
