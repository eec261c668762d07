#pragma once
// A picture of the explorer's state, north up, one pixel per grid cell over the touched area:
// unknown gray, free white, occupied black, frontiers blue, the plan red, the goal green.
#include <string>

#include "ceilsim/explore/coverage_plot.h"
#include "ceilsim/explore/explorer.h"

namespace ceilsim {

Image<Rgb> DrawExplorerGrid(const Explorer& explorer);
// Throws InputError when the file cannot be written.
void WriteExplorerGrid(const std::string& path, const Explorer& explorer);

}  // namespace ceilsim
