#include "web/probe_session.h"

#include <imgui.h>

#include <cstdio>

#include "ceilsim/core/error.h"

namespace ceilsim::web {

namespace {
void Track(std::string* json, const char* name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s\"%s\": [%.1f, %.1f, %.1f, %.1f]", json->size() > 1 ? ", " : "", name, a.x, a.y,
                b.x, b.y);
  *json += buf;
}
}  // namespace

void ProbeSession::Widgets() {
  std::string widgets = "{";
  ImGuiIO& io = ImGui::GetIO();
  width_ = int(io.DisplaySize.x);
  height_ = int(io.DisplaySize.y);
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(420, 300), ImGuiCond_Always);
  ImGui::Begin("Probe", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::Button("Click me", ImVec2(160, 40))) ++clicks_;
  Track(&widgets, "Click me");
  ImGui::SameLine();
  ImGui::Text("clicks: %d", clicks_);
  ImGui::InputText("Text", text_, sizeof text_);
  Track(&widgets, "Text");
  ImGui::SliderFloat("Value", &value_, 0.0f, 100.0f, "%.1f");
  Track(&widgets, "Value");
  ImGui::Checkbox("Toggle", &toggle_);
  Track(&widgets, "Toggle");
  ImGui::Separator();
  ImGui::Text("frame %dx%d  mouse %.0f, %.0f  buttons %d%d%d", width_, height_, io.MousePos.x, io.MousePos.y,
              io.MouseDown[0] ? 1 : 0, io.MouseDown[1] ? 1 : 0, io.MouseDown[2] ? 1 : 0);
  for (int k = 0; k < int(IM_ARRAYSIZE(io.KeysDown)); ++k)
    if (ImGui::IsKeyPressed(k, false)) {
      ++key_presses_;
      char name[16];
      if (k >= 32 && k < 127) std::snprintf(name, sizeof name, "%c", char(k));
      else std::snprintf(name, sizeof name, "key %d", k);
      last_key_ = name;
    }
  ImGui::Text("keys pressed: %d  last: %s  mods %s%s%s%s", key_presses_, last_key_.c_str(),
              io.KeyShift ? "shift " : "", io.KeyCtrl ? "ctrl " : "", io.KeyAlt ? "alt " : "",
              io.KeySuper ? "super" : "");
  ImGui::End();
  widgets_ = widgets + "}";
}

std::string ProbeSession::StateJson() {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.6g", double(value_));
  return std::string("{\"ui\": \"probe\", \"clicks\": ") + std::to_string(clicks_) +
         ", \"key_presses\": " + std::to_string(key_presses_) + ", \"last_key\": " + JsonQuote(last_key_) +
         ", \"text\": " + JsonQuote(text_) + ", \"value\": " + buf + ", \"toggle\": " +
         (toggle_ ? "true" : "false") + ", \"frame\": {\"width\": " + std::to_string(width_) +
         ", \"height\": " + std::to_string(height_) + "}}";
}

void ProbeSession::Command(const JsonValue& command) {
  const auto& members = command.AsObject("command");
  const auto reset = command.Find("reset");
  if (members.size() == 1 && reset && reset->is_string() && reset->AsString("reset") == "clicks") {
    clicks_ = 0;
    key_presses_ = 0;
    return;
  }
  throw InputError("command: the probe UI (--ui probe) has no simulation; it accepts only {\"reset\": \"clicks\"}");
}

}  // namespace ceilsim::web
