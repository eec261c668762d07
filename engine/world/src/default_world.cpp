// The default apartment (docs/world.md): assets/default/ compiled into the library.
#include "ceilsim/core/error.h"
#include "ceilsim/world/world_loader.h"
#include "default_assets.h"

namespace ceilsim {

World DefaultWorld() {
  const std::span<const unsigned char> yaml = default_assets::Find("world.yaml");
  if (yaml.empty()) throw std::logic_error("default world: world.yaml was not embedded");
  return LoadWorldFromText(std::string(yaml.begin(), yaml.end()), "default",
                           [](const std::string& relative) -> std::optional<std::vector<uint8_t>> {
                             const std::span<const unsigned char> bytes = default_assets::Find(relative);
                             if (bytes.empty()) return std::nullopt;
                             return std::vector<uint8_t>(bytes.begin(), bytes.end());
                           });
}

}  // namespace ceilsim
