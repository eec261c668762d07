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

// A PNG whose chunk claims more bytes than the file holds after it: "" when every chunk up to
// IEND (or the end of the file) fits. stb_image grows its IDAT buffer to what a chunk's length
// claims before it reads it, so 79 bytes claiming a 1.9 GB IDAT made it allocate 1.9 GB.
std::string PngChunkProblem(std::span<const uint8_t> f) {
  size_t at = 8;  // after the signature
  while (at + 8 <= f.size()) {
    const uint64_t length = (uint64_t(f[at]) << 24) | (uint64_t(f[at + 1]) << 16) |
                            (uint64_t(f[at + 2]) << 8) | uint64_t(f[at + 3]);
    std::string type;
    for (size_t k = 4; k < 8; ++k) type += std::isprint(f[at + k]) ? char(f[at + k]) : '?';
    const uint64_t left = f.size() - at - 8;  // after the length and the type
    if (length + 4 > left)                    // the data and its CRC
      return "has a PNG chunk '" + type + "' at byte " + std::to_string(at) + " that claims " +
             std::to_string(length) + " bytes, more than the " +
             std::to_string(left < 4 ? 0 : left - 4) + " the file holds after it";
    if (type == "IEND") break;
    at += 12 + size_t(length);
  }
  return "";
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
  static constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (file.size() >= 8 && std::equal(kPngSignature, kPngSignature + 8, file.begin()))
    return PngChunkProblem(file);
  return "";
}

}  // namespace ceilsim
