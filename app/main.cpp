// ceilsim: one executable, verbs for headless work and the GUI.
// Exit codes: 0 success, 1 a failure while running, 2 bad input (flag, file, value).
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "ceilsim/core/error.h"
#include "cli/verb.h"

namespace ceilsim::cli {

std::vector<Verb>& Verbs() {
  static std::vector<Verb> verbs;
  return verbs;
}

void ParseSize(const std::string& text, const std::string& option, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > 8192 || h > 8192)
    throw InputError(option + ": '" + text + "' is not a size WIDTHxHEIGHT (1..8192 pixels each)");
  *width = w;
  *height = h;
}

}  // namespace ceilsim::cli

int main(int argc, char** argv) {
  using namespace ceilsim::cli;
  CLI::App app{"ceilsim: a simulator for SLAM with a 3D range camera on an indoor robot"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print every verb's options");
  std::sort(Verbs().begin(), Verbs().end(),
            [](const Verb& a, const Verb& b) { return a.name < b.name; });
  std::function<int()> run;
  for (Verb& v : Verbs()) {
    CLI::App* sub = app.add_subcommand(v.name, v.description);
    auto body = std::make_shared<std::function<int()>>(v.setup(*sub));
    sub->callback([body, &run] { run = *body; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "ceilsim: " << e.what() << " (see ceilsim --help)\n";
    return 2;
  } catch (const ceilsim::InputError& e) {
    std::cerr << "ceilsim: " << e.what() << "\n";
    return 2;
  }
  try {
    return run ? run() : 2;
  } catch (const ceilsim::InputError& e) {
    std::cerr << "ceilsim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ceilsim: error: " << e.what() << "\n";
    return 1;
  }
}
