#pragma once
// Whole files for the sweep. Writing goes through ceilsim/core/atomic_file.h
// (WriteFileAtomically: complete or absent), since a sweep counts a run as done by its
// metrics.json and a half-written one must never exist.
#include <string>

#include "ceilsim/core/atomic_file.h"

namespace ceilsim::sweep {

// The whole file; false when it cannot be read.
bool ReadWholeFile(const std::string& path, std::string* text);

}  // namespace ceilsim::sweep
