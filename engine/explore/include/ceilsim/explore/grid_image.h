#pragma once
// A picture of the explorer's state, north up, one pixel per grid cell over the touched area:
// unknown gray, free white, occupied black, frontiers blue, the plan red, the goal green.
#include <string>

#include "ceilsim/explore/coverage.h"
#include "ceilsim/explore/coverage_plot.h"
#include "ceilsim/explore/explorer.h"

namespace ceilsim {

// `scale` pixels per cell (>= 1).
Image<Rgb> DrawExplorerGrid(const Explorer& explorer, int scale = 1);
// Throws InputError when the file cannot be written.
void WriteExplorerGrid(const std::string& path, const Explorer& explorer, int scale = 1);

// The coverage score as a picture, one pixel per WORLD cell, north up: walls dark gray, floor
// the robot cannot reach black, reachable floor the grid marks free white, marks unknown red
// and marks occupied orange (a wall moved there by the estimate's drift, or a flying pixel).
Image<Rgb> DrawCoverageMisses(const World& world, const CoverageScorer& scorer,
                              const OccupancyGrid& grid);
// Throws InputError when the file cannot be written.
void WriteCoverageMisses(const std::string& path, const World& world, const CoverageScorer& scorer,
                         const OccupancyGrid& grid);

}  // namespace ceilsim
