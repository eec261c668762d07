#pragma once
// The render thread: owns the off-screen GL context (gui::PlatformOsmesa with a real clock), the
// ImGui context and the session. It renders only when something can have changed: input
// waiting, a task from an HTTP thread, a few settling frames after either, or a busy session.
// A rendered frame whose pixels equal the last published one is not sent. Idle, the thread
// sleeps on a condition variable. The encoder thread sends a changed frame whole or as a delta
// (frame_hub.h).
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "gui/gui_context.h"
#include "gui/platform.h"
#include "web/frame_hub.h"
#include "web/web_platform.h"
#include "web/web_session.h"

namespace ceilsim::web {

struct RenderLoopOptions {
  int width = 1280, height = 800;
  int jpeg_quality = 80;
  double max_fps = 60.0;  // frames/s cap while input flows or the session is busy
  int settle_frames = 3;  // frames rendered after the last input or task
};

struct RenderStats {
  uint64_t frames_rendered = 0, frames_published = 0;
  uint64_t delta_frames = 0;  // of frames_published
  double last_render_ms = 0.0, last_encode_ms = 0.0;
  double last_area_percent = 0.0;  // of the frame, in the last publication (100: whole)
  int width = 0, height = 0;
};

class RenderLoop {
 public:
  using SessionFactory = std::function<std::unique_ptr<WebSession>()>;

  RenderLoop(RenderLoopOptions options, FrameHub& hub);
  ~RenderLoop();
  RenderLoop(const RenderLoop&) = delete;
  RenderLoop& operator=(const RenderLoop&) = delete;

  // Starts the thread; the factory runs there once the GL context exists. Rethrows what the
  // context or the factory threw.
  void Start(SessionFactory factory);
  // Calls Shutdown on the session, ends the thread. Idempotent.
  void Stop();

  // Queues a batch of events in order (thread-safe).
  void PushInput(std::vector<gui::InputEvent> events);
  // Runs `task` on the render thread between frames and waits for it; rethrows its exception.
  // Throws std::runtime_error when the loop is not running.
  void Run(const std::function<void(WebSession&)>& task);

  RenderStats stats() const;
  bool running() const { return running_; }

 private:
  void Main(SessionFactory factory, std::promise<void>* started);
  class Encoder;
  void Loop(WebPlatform& platform, gui::GuiContext& gui, WebSession& session);

  RenderLoopOptions options_;
  FrameHub& hub_;
  std::thread thread_;
  std::atomic<bool> running_{false};

  mutable std::mutex mutex_;  // guards the members below and stats_
  std::condition_variable cv_;
  bool stop_ = false;
  std::vector<gui::InputEvent> input_;
  std::deque<std::function<void(WebSession&)>> tasks_;
  RenderStats stats_;
};

}  // namespace ceilsim::web
