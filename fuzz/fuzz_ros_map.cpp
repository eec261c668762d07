// A ROS map_server YAML and its PGM (or any image), through the same loader as world YAML;
// the corpus holds map_server files.
#include "fuzz_world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ceilsim::fuzz::LoadWorldParts(data, size);
  return 0;
}
