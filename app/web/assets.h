#pragma once
// The page's files in app/web/assets/, embedded at build time (cmake/CeilsimEmbed.cmake): the
// server answers fixed routes from these bytes and never opens a file named by a request.
#include <span>
#include <string_view>

namespace ceilsim::web::assets {
// Bytes of app/web/assets/<name> ("page.html"), empty when there is no such file.
std::span<const unsigned char> Find(std::string_view name);
}  // namespace ceilsim::web::assets
