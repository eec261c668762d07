#pragma once
// Error policy (STYLE.md habit 4): bad input from a user (file, CLI, UI, network) throws
// InputError with a message naming the file, the field and the value; the command line turns
// it into one line on stderr and exit code 2. Programming mistakes assert.
#include <stdexcept>
#include <string>

namespace ceilsim {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A request that names what its sender may not have (a file outside the folders a server
// offers): refused, never attempted. The web API answers 403. The message quotes no file.
class AccessDenied : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ceilsim
