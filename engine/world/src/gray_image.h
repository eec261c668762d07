#pragma once
// Decoding an image file's bytes to one 8-bit gray channel, for the world loaders (internal).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace ceilsim::detail {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<uint8_t> gray;  // width*height, row 0 at the TOP (as stored in the file)
  uint8_t at(int col, int row) const { return gray[size_t(row) * width + col]; }
};

// Any format stb_image reads (PNG, BMP, PGM, TGA, JPEG...); 16-bit files are reduced to 8 bits.
// Gray is the mean of the colour channels (what ROS map_server uses); alpha is ignored.
// Returns nullopt and sets *why (stb_image's reason) when the bytes are not an image.
std::optional<GrayImage> DecodeGray(std::span<const uint8_t> bytes, std::string* why);

// Width and height from the image's header, without decoding it; nullopt when stb_image does
// not recognise the bytes.
struct ImageSize {
  int width = 0, height = 0;
};
std::optional<ImageSize> PeekSize(std::span<const uint8_t> bytes);

}  // namespace ceilsim::detail
