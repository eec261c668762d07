#pragma once
// Which files the UI may read and write on a user's behalf. The desktop window, snapshots and
// scripts take any path the user types (it is their machine). A served UI (`ceilsim serve`)
// takes only *names*: worlds from a folder fixed when the server starts, scenarios from another,
// so a browser or an API client can never make the server read or write a file of its choosing
// (docs/reliability.md).
#include <string>
#include <vector>

#include "ceilsim/core/error.h"

namespace ceilsim::gui {

struct FileAccess {
  bool names_only = false;
  // names_only: worlds are "default" (built in) or NAME / NAME.yaml in this folder ("" = the
  // built-in world only).
  std::string worlds_dir;
  // names_only: scenarios are saved and loaded as NAME.yaml in this folder ("" = not at all).
  std::string scenarios_dir;

  // The world to load for what the user gave: the path itself, or (names_only) "default" or
  // the world file NAME names inside worlds_dir. Throws ceilsim::AccessDenied (the web API answers
  // 403).
  std::string World(const std::string& given) const;
  // The scenario file to read (write = false) or write for what the user gave. Throws
  // ceilsim::AccessDenied (the web API answers 403).
  std::string Scenario(const std::string& given, bool write) const;
  // names_only: the world names on offer, sorted ("default" first).
  std::vector<std::string> WorldNames() const;
};

// A name: 1-64 characters of [A-Za-z0-9_.-], not starting with '.'.
bool IsPlainName(const std::string& name);

// Checks a folder given at start (serve --worlds / --scenarios); throws InputError naming the
// option when it is not a readable folder. Returns its canonical path.
std::string CanonicalFolder(const std::string& dir, const std::string& option);

}  // namespace ceilsim::gui
