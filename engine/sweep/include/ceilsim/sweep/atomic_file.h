#pragma once
// Whole-file writes that are either complete or absent: the text goes to a temporary file in
// the same folder, is flushed to disk, and is renamed over `path` (rename is atomic on POSIX).
// A sweep counts a run as done by its metrics.json, so a half-written one must never exist.
#include <string>

namespace ceilsim::sweep {

// Throws InputError naming the path when it cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& text);
// The whole file; false when it cannot be read.
bool ReadWholeFile(const std::string& path, std::string* text);

}  // namespace ceilsim::sweep
