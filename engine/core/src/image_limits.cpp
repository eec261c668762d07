#include "ceilsim/core/image_limits.h"

#include <algorithm>
#include <cctype>

namespace ceilsim {
namespace {

// Bytes a binary PGM (P5) or PPM (P6) needs: its header (magic, width, height, maxval, '#'
// comments, one whitespace after maxval; netpbm.sourceforge.net/doc/pgm.html) and a sample a
// channel a pixel, two bytes each when maxval > 255. 0 when the header does not parse.
long long PnmBytes(std::span<const uint8_t> f, long long pixels) {
  size_t i = 2;
  long long v[3] = {0, 0, 0};
  for (long long& value : v) {
    for (;;) {  // whitespace and comments
      while (i < f.size() && std::isspace(f[i])) ++i;
      if (i < f.size() && f[i] == '#') {
        while (i < f.size() && f[i] != '\n') ++i;
        continue;
      }
      break;
    }
    if (i >= f.size() || !std::isdigit(f[i])) return 0;
    for (; i < f.size() && std::isdigit(f[i]); ++i)
      value = std::min(10 * value + (f[i] - '0'), 1LL << 40);
  }
  const long long samples = pixels * (f[1] == '6' ? 3 : 1);  // width and height as stb read them
  return (long long)i + 1 + samples * (v[2] > 255 ? 2 : 1);
}

}  // namespace

std::string ImageHeaderProblem(std::span<const uint8_t> file, int width, int height) {
  const std::string dims = std::to_string(width) + "x" + std::to_string(height) + " pixels";
  if (width <= 0 || height <= 0) return "is " + dims + ": it has no pixel";
  const long long pixels = (long long)width * height;
  if (pixels > kMaxImagePixels) return "is " + dims + ", above the limit of " + kMaxImagePixelsText;
  const long long bytes = (long long)file.size();
  long long needed = (pixels + 8 * 1032 - 1) / (8 * 1032);  // the best any compression does
  if (file.size() >= 2 && file[0] == 'P' && (file[1] == '5' || file[1] == '6'))
    needed = std::max(needed, PnmBytes(file, pixels));  // binary PGM / PPM: every sample stored
  if (bytes < needed)
    return "is " + dims + " by its header, more than its " + std::to_string(bytes) +
           " bytes can hold (at least " + std::to_string(needed) + ")";
  return "";
}

}  // namespace ceilsim
