// ReadTransformFile (engine/localization) on any bytes, with and without a T_init block.
#include "ceilsim/core/error.h"
#include "ceilsim/localization/transform_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ceilsim;
  try {
    const Eigen::Isometry3d T = localization::ReadTransformFile(fuzz::AsFile(data, size, "t.txt"));
    (void)localization::FormatTransform(T);
  } catch (const InputError&) {
  }
  return 0;
}
