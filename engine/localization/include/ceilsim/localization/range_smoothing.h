#pragma once
// Edge-aware smoothing of a range image before registration (as KinectFusion filters depth
// before ICP; Newcombe et al. 2011). A Kinect-class sensor quantises disparity, so 1/z comes in
// steps and a sloping surface is measured as terraces of constant depth a few pixels wide
// (steps of about c z^2). The terraces sit at fixed depths from the camera and move with it;
// ICP against a map built from earlier, differently placed terraces locks onto them and drags
// the pose (docs/localization.md "Range smoothing"). A box filter wider than a terrace turns
// the steps back into a slope; the tolerance keeps depth discontinuities.
#include <string>

#include "ceilsim/core/image.h"

namespace ceilsim::localization {

struct RangeSmoothingOptions {
  int radius_px = 3;                   // box half-width, rows then columns; 0 = copy
  double tolerance_steps = 1.5;        // neighbours within this many quantisation steps...
  double quant_coefficient = 0.00285;  // 1/m: a step is c r^2 (the sensor's, as the robot knows it)
  // ...plus 3 sigma of the axial noise sigma(r) = a + b (r - c)^2 (m, 1/m, m)
  double sigma_a = 0.0012, sigma_b = 0.0019, sigma_c = 0.4;
  int threads = 2;  // rows split between threads; the result is the same for any count
  // Throws InputError naming `what`.field when a value is out of range.
  void Validate(const std::string& what) const;
};

// Each valid pixel (> 0) becomes the mean of the valid pixels within radius_px along its row
// whose range is within the tolerance of its own; then the same along columns (valid pixels of
// the input only). Invalid pixels stay 0.
ImageF SmoothRange(const ImageF& range, const RangeSmoothingOptions& options);

}  // namespace ceilsim::localization
