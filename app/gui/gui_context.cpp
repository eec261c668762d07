#include "gui/gui_context.h"

#include <imgui.h>

#include <stdexcept>
#include <string>

#include "gui/gl_loader.h"
#include "imgui_impl_opengl3.h"
#include "gui/platform_glfw.h"

namespace ceilsim::gui {

namespace {
Platform* g_loader_platform = nullptr;
void (*GetProc(const char* name))() { return g_loader_platform->GetProcAddress(name); }
}  // namespace

GuiContext::GuiContext(Platform& platform, double fixed_delta)
    : platform_(platform), fixed_delta_(fixed_delta) {
  g_loader_platform = &platform;
  if (const char* missing = CeilsimLoadGl(&GetProc))
    throw std::runtime_error(platform.Name() + ": OpenGL function " + missing + " not available");
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layout comes from the code, not from a file left behind
  io.LogFilename = nullptr;
  InputFeeder::ConfigureKeyMap(io);
  if (platform.Name() == "glfw") {
    io.ClipboardUserData = &platform;
    io.GetClipboardTextFn = &PlatformGlfw::GetClipboard;
    io.SetClipboardTextFn = &PlatformGlfw::SetClipboard;
  }
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0.0f;
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    ImGui::DestroyContext();
    throw std::runtime_error("ImGui's OpenGL 3 renderer could not start");
  }
  last_time_ = platform.Time();
}

GuiContext::~GuiContext() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

bool GuiContext::Frame(const std::function<void()>& widgets, RgbaImage* capture) {
  std::vector<InputEvent> events;
  platform_.PollEvents(&events);
  feeder_.Push(events);
  ImGuiIO& io = ImGui::GetIO();
  bool resized = false, close = false;
  int rw = 0, rh = 0;
  feeder_.Apply(io, &resized, &rw, &rh, &close);
  if (close) close_ = true;
  int width = 0, height = 0;
  platform_.FramebufferSize(&width, &height);
  io.DisplaySize = ImVec2(float(width), float(height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  const double now = platform_.Time();
  io.DeltaTime = fixed_delta_ > 0 ? float(fixed_delta_) : float(std::max(1e-4, now - last_time_));
  last_time_ = now;

  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  widgets();
  ImGui::Render();

  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  glClearColor(0.10f, 0.10f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (capture) *capture = ReadFrame(width, height);
  platform_.Present();
  ++frames_;
  return !close_ && !platform_.ShouldClose();
}

}  // namespace ceilsim::gui
