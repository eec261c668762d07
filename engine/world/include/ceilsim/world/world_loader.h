#pragma once
// Loading worlds: ceilsim's world YAML, ROS map_server YAML, and the built-in default world.
// Bad input throws InputError naming the file, the field and the value; unknown keys become
// World::warnings.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ceilsim/world/world.h"

namespace ceilsim {

// Reads a world YAML file (ceilsim's or ROS map_server's, told apart by their keys).
World LoadWorld(const std::string& yaml_path);
// "default" loads the built-in world; anything else is a path.
World LoadWorldOrDefault(const std::string& path_or_default);
// The default apartment, compiled into the binary from assets/default/.
World DefaultWorld();

// Loads from YAML text; `read` returns a file's bytes given its path relative to the YAML
// (nullopt when missing). `name` is used in messages.
using FileReader = std::function<std::optional<std::vector<uint8_t>>(const std::string& relative)>;
World LoadWorldFromText(const std::string& yaml_text, const std::string& name, const FileReader& read);

}  // namespace ceilsim
