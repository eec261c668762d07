#include "web/jpeg_encoder.h"

#include <turbojpeg.h>

#include <stdexcept>

namespace ceilsim::web {

JpegEncoder::JpegEncoder(int quality, bool full_chroma)
    : handle_(tjInitCompress()), quality_(quality), full_chroma_(full_chroma) {
  if (!handle_) throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr());
}

JpegEncoder::~JpegEncoder() { tjDestroy(handle_); }

std::string JpegEncoder::Encode(const gui::RgbaImage& image) {
  unsigned char* out = nullptr;
  unsigned long size = 0;
  if (tjCompress2(handle_, image.pixels.data(), image.width, 0, image.height, TJPF_RGBA, &out,
                  &size, full_chroma_ ? TJSAMP_444 : TJSAMP_420, quality_, TJFLAG_FASTDCT) != 0) {
    const std::string why = tjGetErrorStr2(handle_);
    tjFree(out);
    throw std::runtime_error("TurboJPEG: " + why);
  }
  std::string jpeg(reinterpret_cast<const char*>(out), size);
  tjFree(out);
  return jpeg;
}

}  // namespace ceilsim::web
