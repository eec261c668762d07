#pragma once
// The coverage-over-time plot: coverage (0..100 %) against step, axes with ticks and labels,
// drawn into an RGB image with stb_easy_font labels and written as PNG with stb_image_write.
#include <string>
#include <vector>

#include "ceilsim/core/canvas.h"
#include "ceilsim/core/image.h"
#include "ceilsim/explore/exploration_run.h"

namespace ceilsim {

// Draws the plot (width x height pixels). Needs at least one sample.
Image<Rgb> DrawCoveragePlot(const std::vector<CoverageSample>& samples, const std::string& title,
                            int width = 640, int height = 400);
// Writes DrawCoveragePlot as PNG; throws InputError when the file cannot be written.
void WriteCoveragePlot(const std::string& path, const std::vector<CoverageSample>& samples,
                       const std::string& title);

}  // namespace ceilsim
