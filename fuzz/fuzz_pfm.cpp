// ReadPfm on any bytes; an image it reads is written and read back bit for bit.
#include <cstdlib>
#include <cstring>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ceilsim;
  ImageF image;
  try {
    image = ReadPfm(fuzz::AsFile(data, size, "in.pfm"));
  } catch (const InputError&) {
    return 0;
  }
  const std::string out = (fuzz::ScratchDir() / "out.pfm").string();
  WritePfm(out, image);
  const ImageF back = ReadPfm(out);
  if (back.width != image.width || back.height != image.height ||
      std::memcmp(back.data.data(), image.data.data(), image.data.size() * sizeof(float)) != 0)
    std::abort();
  return 0;
}
