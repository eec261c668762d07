#pragma once
// What the fuzz targets share: the input as a file (most readers take a path) and the input
// split into parts (a world YAML and the images it names). A target catches InputError only:
// any other exception, a crash, a sanitizer report or a hang is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace ceilsim::fuzz {

// A folder of this process's own under the temporary directory.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("ceilsim_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes the input to ScratchDir()/name and returns the path.
inline std::string AsFile(const uint8_t* data, size_t size, const std::string& name) {
  const std::string path = (ScratchDir() / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

// The parts of an input separated by a line "--8<--" (first part: the text, then one file
// each, in the order they are asked for).
constexpr std::string_view kPartSeparator = "\n--8<--\n";
inline std::vector<std::string> SplitParts(const uint8_t* data, size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  size_t start = 0;
  for (;;) {
    const size_t at = all.find(kPartSeparator, start);
    parts.emplace_back(
        all.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + kPartSeparator.size();
  }
}

}  // namespace ceilsim::fuzz
