#pragma once
// Desktop platform: a resizable GLFW window with an OpenGL 3.3 core context and vsync. GLFW's
// callbacks become InputEvents (mouse positions converted to framebuffer pixels).
#include <memory>

#include "gui/platform.h"

namespace ceilsim::gui {

class PlatformGlfw : public Platform {
 public:
  // Throws std::runtime_error when there is no display or no 3.3 core context.
  PlatformGlfw(int width, int height, const std::string& title);
  ~PlatformGlfw() override;
  PlatformGlfw(const PlatformGlfw&) = delete;
  PlatformGlfw& operator=(const PlatformGlfw&) = delete;

  GlProc GetProcAddress(const char* name) const override;
  void FramebufferSize(int* width, int* height) const override;
  void PollEvents(std::vector<InputEvent>* out) override;
  void Present() override;
  bool ShouldClose() const override;
  double Time() const override;
  std::string Name() const override { return "glfw"; }
  // Clipboard for ImGui.
  static const char* GetClipboard(void* platform);
  static void SetClipboard(void* platform, const char* text);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ceilsim::gui
