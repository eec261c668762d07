#pragma once
// The GLSL sources in shaders/, embedded at build time (cmake/CeilsimEmbed.cmake).
#include <span>
#include <string_view>

namespace ceilsim::gui::shaders {
// Bytes of shaders/<name> ("points.vert"), empty when there is no such file.
std::span<const unsigned char> Find(std::string_view name);
}  // namespace ceilsim::gui::shaders
