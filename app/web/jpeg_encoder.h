#pragma once
// RGBA frames to JPEG with libjpeg-turbo's TurboJPEG API, fast DCT: 4:2:0 (whole frames, ~2-4 ms
// at 1280x800) or 4:4:4 (delta atlases: every 8 x 8 block decodes on its own, no chroma from a
// neighbouring piece).
#include <string>

#include "gui/platform.h"

namespace ceilsim::web {

class JpegEncoder {
 public:
  explicit JpegEncoder(int quality = 80, bool full_chroma = false);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // Throws std::runtime_error with TurboJPEG's message when compression fails.
  std::string Encode(const gui::RgbaImage& image);

 private:
  void* handle_ = nullptr;
  int quality_;
  bool full_chroma_;
};

}  // namespace ceilsim::web
