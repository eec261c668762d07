#pragma once
// What `ceilsim serve` serves: a UI and the state behind it. Every call happens on the render
// thread that owns the GL context, between frames; HTTP threads reach a session only through
// RenderLoop::Run, so a session needs no locks of its own.
#include <string>

#include "ceilsim/core/image.h"
#include "ceilsim/core/io.h"
#include "web/json_value.h"

namespace ceilsim::web {

class WebSession {
 public:
  virtual ~WebSession() = default;

  // Builds one frame of the UI (ImGui calls, between NewFrame and Render).
  virtual void Widgets() = 0;
  // True while the session wants frames with no input arriving (simulation playing,
  // continuous measurement); false lets the loop sleep once the picture has settled.
  virtual bool Busy() const = 0;

  // GET /api/state: a JSON object.
  virtual std::string StateJson() = 0;
  // POST /api/command: one JSON object; throws InputError naming what is wrong. A command
  // may take several frames (a drive is split into steps, one a frame, as the UI runs it):
  // the server answers once CommandPending() is false.
  virtual void Command(const JsonValue& command) = 0;
  virtual bool CommandPending() const { return false; }
  // GET /api/widgets: {"name": [x0, y0, x1, y1], ...} in framebuffer pixels, where each named
  // widget was drawn last frame (scripts and tests click them by name).
  virtual std::string WidgetsJson() const { return "{}"; }
  // The latest RANGE image in metres (empty when there is none yet).
  virtual ImageF Range() = 0;
  // The map's points.
  virtual PointCloud Map() = 0;
  // Called once before the loop ends (Ctrl-C, SIGTERM): finish what the user asked to save.
  virtual void Shutdown() {}
};

}  // namespace ceilsim::web
