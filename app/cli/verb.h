#pragma once
// Command-line verbs register themselves: a verb file defines a static VerbRegistration that
// adds its subcommand to the CLI11 app and returns the function that runs it.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace ceilsim::cli {

struct Verb {
  std::string name;
  // Adds options to `sub`; returns what to run once parsing succeeded (returns the exit code).
  std::function<std::function<int()>(CLI::App& sub)> setup;
  std::string description;
};

std::vector<Verb>& Verbs();

struct VerbRegistration {
  explicit VerbRegistration(Verb v) { Verbs().push_back(std::move(v)); }
};

// Parses "WxH" into width and height; throws InputError naming the option.
void ParseSize(const std::string& text, const std::string& option, int* width, int* height);

}  // namespace ceilsim::cli
