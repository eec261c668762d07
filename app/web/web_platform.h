#pragma once
// The browser's platform: gui::PlatformOsmesa (off-screen llvmpipe, thread-safe PushEvent) with a
// real clock instead of the snapshot's fixed 1/60 s per frame, because the loop renders only on
// demand and ImGui's double-click, key repeat and slider timings need wall time.
#include <chrono>

#include "gui/platform_osmesa.h"

namespace ceilsim::web {

class WebPlatform : public gui::PlatformOsmesa {
 public:
  WebPlatform(int width, int height)
      : gui::PlatformOsmesa(width, height), start_(std::chrono::steady_clock::now()) {}
  double Time() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::string Name() const override { return "web"; }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ceilsim::web
