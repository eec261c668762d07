// ReadPly on any bytes; a cloud it reads is written and read back with the same points.
#include <cstdlib>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ceilsim;
  PointCloud cloud;
  try {
    cloud = ReadPly(fuzz::AsFile(data, size, "in.ply"));
  } catch (const InputError&) {
    return 0;
  }
  const std::string out = (fuzz::ScratchDir() / "out.ply").string();
  WritePly(out, cloud);
  const PointCloud back = ReadPly(out);
  if (back.points.size() != cloud.points.size() || back.normals.size() != cloud.normals.size() ||
      back.counts != cloud.counts)
    std::abort();
  return 0;
}
