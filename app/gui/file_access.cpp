#include "gui/file_access.h"

#include <algorithm>
#include <filesystem>

#include "ceilsim/core/error.h"

namespace ceilsim::gui {

namespace fs = std::filesystem;

namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// `dir`/`file` when it is a regular file whose real location (symlinks resolved) is inside
// `dir`, else "".
std::string Inside(const std::string& dir, const std::string& file) {
  std::error_code ec;
  const fs::path p = fs::path(dir) / file;
  if (!fs::is_regular_file(p, ec)) return "";
  const fs::path real = fs::canonical(p, ec);
  if (ec) return "";
  const fs::path root = fs::canonical(dir, ec);
  if (ec) return "";
  const std::string r = root.string() + "/";
  return real.string().rfind(r, 0) == 0 ? real.string() : "";
}

}  // namespace

bool IsPlainName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

std::string CanonicalFolder(const std::string& dir, const std::string& option) {
  std::error_code ec;
  if (dir.empty()) throw InputError(option + ": expected a folder");
  if (!fs::is_directory(dir, ec)) throw InputError(option + ": '" + dir + "' is not a folder");
  return fs::canonical(dir).string();
}

std::string FileAccess::World(const std::string& given) const {
  if (!names_only) return given;
  if (given == "default") return given;
  const std::string offer = "this server offers: " + [&] {
    std::string s;
    for (const std::string& n : WorldNames()) s += (s.empty() ? "" : ", ") + n;
    return s;
  }();
  if (!IsPlainName(given))
    throw AccessDenied("load_world: a served UI takes a world name, not a path (" + offer + ")");
  if (!worlds_dir.empty()) {
    for (const std::string& file : {given, given + ".yaml"}) {
      if (!EndsWith(file, ".yaml")) continue;
      const std::string path = Inside(worlds_dir, file);
      if (!path.empty()) return path;
    }
  }
  throw AccessDenied("load_world: no world named '" + given + "' (" + offer + ")");
}

std::string FileAccess::Scenario(const std::string& given, bool write) const {
  if (!names_only) return given;
  if (scenarios_dir.empty())
    throw AccessDenied(
        "scenario files are off in this served UI (start ceilsim serve with --scenarios DIR)");
  std::string name = given;
  if (!EndsWith(name, ".yaml")) name += ".yaml";
  if (!IsPlainName(name))
    throw AccessDenied(
        "scenario: a served UI takes a scenario name (letters, digits, _ - .), not a path");
  if (write) {
    const fs::path p = fs::path(scenarios_dir) / name;
    std::error_code ec;
    // An existing entry must be a plain file inside the folder (no symlink out of it).
    if (fs::exists(fs::symlink_status(p, ec)) && Inside(scenarios_dir, name).empty())
      throw AccessDenied("scenario: '" + name + "' is not a plain file of the scenarios folder");
    return p.string();
  }
  const std::string path = Inside(scenarios_dir, name);
  if (path.empty()) throw AccessDenied("scenario: no scenario named '" + name + "'");
  return path;
}

std::vector<std::string> FileAccess::WorldNames() const {
  std::vector<std::string> names;
  std::error_code ec;
  if (!worlds_dir.empty()) {
    for (const auto& e : fs::directory_iterator(worlds_dir, ec)) {
      const std::string file = e.path().filename().string();
      if (!EndsWith(file, ".yaml") || !IsPlainName(file)) continue;
      if (Inside(worlds_dir, file).empty()) continue;
      names.push_back(file.substr(0, file.size() - 5));
    }
  }
  std::sort(names.begin(), names.end());
  names.erase(std::remove(names.begin(), names.end(), "default"), names.end());
  names.insert(names.begin(), "default");
  return names;
}

}  // namespace ceilsim::gui
