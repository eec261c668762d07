#include "errors.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "bindings.h"

namespace ceilsim::python {

bool CanOpen(const std::string& path, FileAccess access, bool* not_found) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (access == FileAccess::kRead) {
    *not_found = !fs::exists(path, ec);
    return !*not_found && !fs::is_directory(path, ec) && std::ifstream(path).good();
  }
  const fs::path parent = fs::path(path).parent_path();
  *not_found = !parent.empty() && !fs::is_directory(parent, ec);
  const std::string folder = parent.empty() ? "." : parent.string();
  return !*not_found && !fs::is_directory(path, ec) && ::access(folder.c_str(), W_OK) == 0;
}

void BindErrors(py::module_& m) {
  (void)m;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileError& e) {
      PyErr_SetString(e.not_found ? PyExc_FileNotFoundError : PyExc_OSError, e.message.c_str());
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace ceilsim::python
