#pragma once
// The largest image ceilsim reads from a file (PFM, PNG16, world and map images): a header
// that claims more is refused, naming this limit, before anything is allocated or decoded.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace ceilsim {

constexpr long long kMaxImagePixels = 1LL << 26;  // 8192 x 8192
constexpr const char* kMaxImagePixelsText = "67108864 pixels (8192 x 8192)";

// What is wrong with an image file (its bytes) whose header says width x height, or "" when
// nothing is: more pixels than kMaxImagePixels, no pixel, or more pixels than its bytes can
// hold. stb_image allocates what a header claims and fills what the file lacks with whatever
// memory held, so this is checked first: a binary PGM/PPM must hold its header and every
// sample; no other format compresses more than deflate's 1032:1 at one bit a pixel. A PNG's
// chunks must each fit in the file (stb_image allocates what a chunk's length claims).
std::string ImageHeaderProblem(std::span<const uint8_t> file, int width, int height);

}  // namespace ceilsim
