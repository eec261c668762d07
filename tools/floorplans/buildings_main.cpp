// Writes the building corpus (buildings.h): build/bin/buildings [OUT_DIR] [NAME...]; every
// building at its corpus seed, by default into the source tree's assets/corpus/.
#include <cstdio>
#include <string>
#include <vector>

#include "buildings.h"

int main(int argc, char** argv) {
  namespace b = ceilsim::buildings;
  const std::string dir =
      argc > 1 ? argv[1] : std::string(CEILSIM_SOURCE_DIR) + "/assets/corpus";
  std::vector<std::string> names(argv + (argc > 2 ? 2 : argc), argv + argc);
  if (names.empty()) names = b::Names();
  for (const std::string& n : names) {
    try {
      if (!b::Write(b::Make(n, b::DefaultSeed(n)), dir)) return 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    std::printf("buildings: wrote %s/%s.{yaml,pgm}\n", dir.c_str(), n.c_str());
  }
  return 0;
}
