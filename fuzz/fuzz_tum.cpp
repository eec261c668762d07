// ReadTum on any bytes; a trajectory it reads is written and read back with as many poses.
#include <cstdlib>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ceilsim;
  std::vector<StampedPose> poses;
  try {
    poses = ReadTum(fuzz::AsFile(data, size, "in.txt"));
  } catch (const InputError&) {
    return 0;
  }
  const std::string out = (fuzz::ScratchDir() / "out.txt").string();
  WriteTum(out, poses);
  try {
    if (ReadTum(out).size() != poses.size()) std::abort();
  } catch (const InputError&) {
    std::abort();  // what WriteTum wrote, ReadTum must read
  }
  return 0;
}
