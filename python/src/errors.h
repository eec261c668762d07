#pragma once
// The engine's InputError reaches Python as ValueError with the engine's message. When the file
// a call names cannot be opened, the same message comes as OSError instead (FileNotFoundError
// when the file or its folder does not exist), so that `except OSError` works as for open().
#include <string>
#include <utility>

#include "ceilsim/core/error.h"

namespace ceilsim::python {

enum class FileAccess { kRead, kWrite };

// Thrown by the wrappers below; the module's translator turns it into the OSError subclass.
struct FileError {
  std::string message;
  bool not_found = false;
};

// Whether `path` can be opened as `access` needs (the folder must exist for kWrite).
bool CanOpen(const std::string& path, FileAccess access, bool* not_found);

// Runs fn(); an InputError while `path` cannot be opened becomes a FileError.
template <typename Fn>
auto WithFile(const std::string& path, FileAccess access, Fn&& fn) {
  try {
    return std::forward<Fn>(fn)();
  } catch (const InputError& e) {
    bool not_found = false;
    if (!CanOpen(path, access, &not_found)) throw FileError{e.what(), not_found};
    throw;
  }
}

}  // namespace ceilsim::python
