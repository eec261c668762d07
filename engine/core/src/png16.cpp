#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/image_limits.h"
#include "ceilsim/core/io.h"

namespace ceilsim {
namespace {

// stb_image_write has no 16-bit PNG writer, so the PNG is written here: stored (uncompressed)
// deflate blocks inside zlib, CRC-32 and Adler-32 computed per the PNG specification.
uint32_t Crc32(const uint8_t* data, size_t n, uint32_t crc = 0) {
  static uint32_t table[256];
  static bool init = false;
  if (!init) {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
    init = true;
  }
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void PutU32(std::vector<uint8_t>& v, uint32_t x) {
  v.push_back(uint8_t(x >> 24));
  v.push_back(uint8_t(x >> 16));
  v.push_back(uint8_t(x >> 8));
  v.push_back(uint8_t(x));
}

void Chunk(std::vector<uint8_t>& png, const char* type, const std::vector<uint8_t>& body) {
  PutU32(png, uint32_t(body.size()));
  std::vector<uint8_t> tb(type, type + 4);
  tb.insert(tb.end(), body.begin(), body.end());
  png.insert(png.end(), tb.begin(), tb.end());
  PutU32(png, Crc32(tb.data(), tb.size()));
}

}  // namespace

void WritePng16(const std::string& path, const ImageF& metres) {
  const int w = metres.width, h = metres.height;
  std::vector<uint8_t> raw;  // filter byte 0 + big-endian 16-bit samples per row
  raw.reserve(size_t(h) * (1 + 2 * size_t(w)));
  for (int row = 0; row < h; ++row) {
    raw.push_back(0);
    for (int u = 0; u < w; ++u) {
      const double m = metres.at(u, row);
      const double units = (m > 0 && std::isfinite(m)) ? std::round(m * kPng16UnitsPerMetre) : 0.0;
      const uint16_t v = uint16_t(std::clamp(units, 0.0, 65535.0));
      raw.push_back(uint8_t(v >> 8));
      raw.push_back(uint8_t(v & 0xFF));
    }
  }
  std::vector<uint8_t> z = {0x78, 0x01};
  uint32_t a = 1, b = 0;
  for (uint8_t c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  for (size_t off = 0; off < raw.size() || off == 0; off += 65535) {
    const size_t n = std::min<size_t>(65535, raw.size() - off);
    const bool last = off + n >= raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(uint8_t(n & 0xFF));
    z.push_back(uint8_t(n >> 8));
    z.push_back(uint8_t(~n & 0xFF));
    z.push_back(uint8_t((~n >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + long(off), raw.begin() + long(off + n));
    if (last) break;
  }
  PutU32(z, (b << 16) | a);
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  PutU32(ihdr, uint32_t(w));
  PutU32(ihdr, uint32_t(h));
  ihdr.insert(ihdr.end(), {16, 0, 0, 0, 0});  // 16-bit gray, deflate, no filter set, no interlace
  Chunk(png, "IHDR", ihdr);
  Chunk(png, "IDAT", z);
  Chunk(png, "IEND", {});
  WriteFileAtomically(path, std::string(reinterpret_cast<const char*>(png.data()), png.size()));
}

ImageF ReadPng16(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  const std::vector<uint8_t> file((std::istreambuf_iterator<char>(in)), {});
  if (in.bad()) throw InputError(path + ": read failed");
  if (file.size() > size_t(INT_MAX)) throw InputError(path + ": the file is too large");
  int w = 0, h = 0, channels = 0;
  // The size from the header first: an image that cannot be is refused before it is decoded.
  if (stbi_info_from_memory(file.data(), int(file.size()), &w, &h, &channels)) {
    const std::string problem = ImageHeaderProblem(file, w, h);
    if (!problem.empty()) throw InputError(path + ": the image " + problem);
  }
  uint16_t* data = stbi_load_16_from_memory(file.data(), int(file.size()), &w, &h, &channels, 1);
  if (!data) throw InputError(path + ": cannot read 16-bit PNG (" + stbi_failure_reason() + ")");
  if (w <= 0 || h <= 0) {
    stbi_image_free(data);
    throw InputError(path + ": the image has no pixel");
  }
  ImageF image(w, h);
  for (size_t i = 0; i < image.data.size(); ++i)
    image.data[i] = float(data[i] / kPng16UnitsPerMetre);
  stbi_image_free(data);
  return image;
}

void WritePreviewPng(const std::string& path, const ImageF& metres, double max_range) {
  std::vector<uint8_t> gray(metres.data.size());
  for (size_t i = 0; i < gray.size(); ++i) {
    const double m = metres.data[i];
    gray[i] = (m > 0) ? uint8_t(std::clamp(255.0 * (1.0 - m / max_range), 1.0, 255.0) + 0.5) : 0;
  }
  WritePng8(path, metres.width, metres.height, 1, gray.data(), metres.width);
}

void WritePng8(const std::string& path, int width, int height, int channels, const uint8_t* data,
               int stride) {
  std::string bytes;
  const auto append = [](void* to, void* chunk, int size) {
    static_cast<std::string*>(to)->append(static_cast<const char*>(chunk), size_t(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, width, height, channels, data, stride))
    throw InputError(path + ": cannot encode PNG");
  WriteFileAtomically(path, bytes);
}

}  // namespace ceilsim
