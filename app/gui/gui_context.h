#pragma once
// Dear ImGui and its OpenGL 3 renderer on a Platform: one frame is poll, feed input, new frame,
// the caller's widgets, render, optional read-back, present (the loop of ImGui's
// example_glfw_opengl3, split so that tests and snapshots can run it frame by frame).
#include <functional>

#include "gui/input_feeder.h"
#include "gui/platform.h"

namespace ceilsim::gui {

class GuiContext {
 public:
  // fixed_delta > 0: every frame advances ImGui's clock by that many seconds (deterministic
  // snapshots); 0: real time from the platform. Throws std::runtime_error when the GL
  // functions or ImGui's renderer cannot be set up.
  GuiContext(Platform& platform, double fixed_delta);
  ~GuiContext();
  GuiContext(const GuiContext&) = delete;
  GuiContext& operator=(const GuiContext&) = delete;

  InputFeeder& feeder() { return feeder_; }
  Platform& platform() { return platform_; }
  // Runs one frame; `widgets` builds the UI. When `capture` is given the finished frame is read
  // back into it. Returns false once the platform asked to close.
  bool Frame(const std::function<void()>& widgets, RgbaImage* capture = nullptr);
  int frame_count() const { return frames_; }

 private:
  Platform& platform_;
  InputFeeder feeder_;
  double fixed_delta_ = 0.0;
  double last_time_ = 0.0;
  int frames_ = 0;
  bool close_ = false;
};

}  // namespace ceilsim::gui
