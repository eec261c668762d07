// ReadPng16 on any bytes (stb_image decodes; ceilsim checks the size first); an image it reads
// is written as a 16-bit PNG and read back to the same units.
#include <cstdlib>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace ceilsim;
  ImageF image;
  try {
    image = ReadPng16(fuzz::AsFile(data, size, "in.png"));
  } catch (const InputError&) {
    return 0;
  }
  const std::string out = (fuzz::ScratchDir() / "out.png").string();
  WritePng16(out, image);
  const ImageF back = ReadPng16(out);
  if (back.width != image.width || back.height != image.height || back.data != image.data)
    std::abort();
  return 0;
}
