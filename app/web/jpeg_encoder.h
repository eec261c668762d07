#pragma once
// RGBA frames to JPEG with libjpeg-turbo's TurboJPEG API (4:2:0, fast DCT: ~5 ms at 1280x800).
#include <string>

#include "gui/platform.h"

namespace ceilsim::web {

class JpegEncoder {
 public:
  explicit JpegEncoder(int quality = 80);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // Throws std::runtime_error with TurboJPEG's message when compression fails.
  std::string Encode(const gui::RgbaImage& image);

 private:
  void* handle_ = nullptr;
  int quality_;
};

}  // namespace ceilsim::web
