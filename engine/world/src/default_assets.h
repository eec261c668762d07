#pragma once
// The files of assets/default/, compiled into ceilsim_world by ceilsim_embed
// (cmake/CeilsimEmbed.cmake), so that DefaultWorld() reads no file.
#include <span>
#include <string_view>

namespace ceilsim::default_assets {

// The bytes of a file given its path relative to assets/default/ ("world.yaml",
// "teacup/00.png"); empty when there is no such file.
std::span<const unsigned char> Find(std::string_view relative_path);

}  // namespace ceilsim::default_assets
