// ceilsim's world YAML (walls, floor height map, voxel objects) and the images it names.
#include "fuzz_world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ceilsim::fuzz::LoadWorldParts(data, size);
  return 0;
}
