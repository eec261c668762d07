#pragma once
// `ceilsim serve --ui probe`: a small diagnostic UI that shows what the browser sends (mouse
// position, buttons, keys, typed text, frame size) and counts clicks, with a text field and a
// slider. It has no simulation; it exists to check a browser, a network path or the input
// transport without the simulator behind it (and the end-to-end tests use it to count clicks).
#include <string>

#include "web/web_session.h"

namespace ceilsim::web {

class ProbeSession : public WebSession {
 public:
  void Widgets() override;
  bool Busy() const override { return false; }
  std::string StateJson() override;
  // Accepts {"reset": "clicks"}; anything else is an InputError.
  void Command(const JsonValue& command) override;
  std::string WidgetsJson() const override { return widgets_; }
  ImageF Range() override { return {}; }
  PointCloud Map() override { return {}; }

 private:
  int clicks_ = 0;
  int key_presses_ = 0;
  char text_[128] = "";
  float value_ = 50.0f;
  bool toggle_ = false;
  std::string last_key_;
  std::string widgets_ = "{}";
  int width_ = 0, height_ = 0;
};

}  // namespace ceilsim::web
