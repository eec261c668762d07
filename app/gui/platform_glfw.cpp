#include "gui/platform_glfw.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdexcept>

namespace ceilsim::gui {

struct PlatformGlfw::Impl {
  GLFWwindow* window = nullptr;
  std::vector<InputEvent> pending;

  static Impl* Of(GLFWwindow* w) { return static_cast<Impl*>(glfwGetWindowUserPointer(w)); }
  // Window coordinates -> framebuffer pixels (they differ on high-DPI screens).
  void Scale(double* x, double* y) const {
    int ww = 0, wh = 0, fw = 0, fh = 0;
    glfwGetWindowSize(window, &ww, &wh);
    glfwGetFramebufferSize(window, &fw, &fh);
    if (ww > 0 && wh > 0) {
      *x *= double(fw) / ww;
      *y *= double(fh) / wh;
    }
  }
};

namespace {

int Mods(int glfw_mods) {
  int m = 0;
  if (glfw_mods & GLFW_MOD_SHIFT) m |= mod::kShift;
  if (glfw_mods & GLFW_MOD_CONTROL) m |= mod::kControl;
  if (glfw_mods & GLFW_MOD_ALT) m |= mod::kAlt;
  if (glfw_mods & GLFW_MOD_SUPER) m |= mod::kSuper;
  return m;
}

void OnCursor(GLFWwindow* w, double x, double y) {
  auto* impl = PlatformGlfw::Impl::Of(w);
  impl->Scale(&x, &y);
  impl->pending.push_back(InputEvent::MouseMove(x, y));
}
void OnButton(GLFWwindow* w, int button, int action, int mods) {
  if (button > 2) return;
  PlatformGlfw::Impl::Of(w)->pending.push_back(
      InputEvent::MouseButton(button, action == GLFW_PRESS, Mods(mods)));
}
void OnScroll(GLFWwindow* w, double dx, double dy) {
  PlatformGlfw::Impl::Of(w)->pending.push_back(InputEvent::Wheel(dx, dy));
}
void OnKey(GLFWwindow* w, int k, int, int action, int mods) {
  if (k < 0 || k >= key::kCount || action == GLFW_REPEAT) return;
  PlatformGlfw::Impl::Of(w)->pending.push_back(InputEvent::Key(k, action == GLFW_PRESS, Mods(mods)));
}
void OnChar(GLFWwindow* w, unsigned int c) {
  PlatformGlfw::Impl::Of(w)->pending.push_back(InputEvent::Text(c));
}
void OnResize(GLFWwindow* w, int width, int height) {
  PlatformGlfw::Impl::Of(w)->pending.push_back(InputEvent::Resize(width, height));
}

}  // namespace

PlatformGlfw::PlatformGlfw(int width, int height, const std::string& title)
    : impl_(std::make_unique<Impl>()) {
  if (!glfwInit()) throw std::runtime_error("GLFW could not start (is there a display? $DISPLAY)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  impl_->window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (impl_->window == nullptr) {
    glfwTerminate();
    throw std::runtime_error("GLFW could not open a window with an OpenGL 3.3 core context");
  }
  glfwSetWindowUserPointer(impl_->window, impl_.get());
  glfwMakeContextCurrent(impl_->window);
  glfwSwapInterval(1);  // vsync
  glfwSetCursorPosCallback(impl_->window, OnCursor);
  glfwSetMouseButtonCallback(impl_->window, OnButton);
  glfwSetScrollCallback(impl_->window, OnScroll);
  glfwSetKeyCallback(impl_->window, OnKey);
  glfwSetCharCallback(impl_->window, OnChar);
  glfwSetFramebufferSizeCallback(impl_->window, OnResize);
}

PlatformGlfw::~PlatformGlfw() {
  glfwDestroyWindow(impl_->window);
  glfwTerminate();
}

Platform::GlProc PlatformGlfw::GetProcAddress(const char* name) const {
  return glfwGetProcAddress(name);
}

void PlatformGlfw::FramebufferSize(int* width, int* height) const {
  glfwGetFramebufferSize(impl_->window, width, height);
}

void PlatformGlfw::PollEvents(std::vector<InputEvent>* out) {
  glfwPollEvents();
  if (glfwWindowShouldClose(impl_->window)) impl_->pending.push_back({InputEvent::Type::kClose});
  out->insert(out->end(), impl_->pending.begin(), impl_->pending.end());
  impl_->pending.clear();
}

void PlatformGlfw::Present() { glfwSwapBuffers(impl_->window); }

bool PlatformGlfw::ShouldClose() const { return glfwWindowShouldClose(impl_->window); }

double PlatformGlfw::Time() const { return glfwGetTime(); }

const char* PlatformGlfw::GetClipboard(void* platform) {
  return glfwGetClipboardString(static_cast<PlatformGlfw*>(platform)->impl_->window);
}

void PlatformGlfw::SetClipboard(void* platform, const char* text) {
  glfwSetClipboardString(static_cast<PlatformGlfw*>(platform)->impl_->window, text);
}

}  // namespace ceilsim::gui
