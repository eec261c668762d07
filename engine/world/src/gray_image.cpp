#include "gray_image.h"

#include <stb_image.h>

#include <climits>

namespace ceilsim::detail {

std::optional<GrayImage> DecodeGray(std::span<const uint8_t> bytes, std::string* why) {
  if (bytes.empty() || bytes.size() > size_t(INT_MAX)) {
    *why = bytes.empty() ? "the file is empty" : "the file is too large";
    return std::nullopt;
  }
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &channels, 0);
  if (!data) {
    *why = stbi_failure_reason() ? stbi_failure_reason() : "unknown format";
    return std::nullopt;
  }
  if (w <= 0 || h <= 0) {
    stbi_image_free(data);
    *why = "no pixel";
    return std::nullopt;
  }
  GrayImage img;
  img.width = w;
  img.height = h;
  img.gray.resize(size_t(w) * h);
  const int colour = channels >= 3 ? 3 : 1;
  for (size_t i = 0; i < img.gray.size(); ++i) {
    const stbi_uc* px = data + i * channels;
    int sum = 0;
    for (int c = 0; c < colour; ++c) sum += px[c];
    img.gray[i] = uint8_t((sum + colour / 2) / colour);
  }
  stbi_image_free(data);
  return img;
}

std::optional<ImageSize> PeekSize(std::span<const uint8_t> bytes) {
  if (bytes.empty() || bytes.size() > size_t(INT_MAX)) return std::nullopt;
  ImageSize size;
  int channels = 0;
  if (!stbi_info_from_memory(bytes.data(), int(bytes.size()), &size.width, &size.height, &channels))
    return std::nullopt;
  return size;
}

}  // namespace ceilsim::detail
