#include "web/render_loop.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "web/jpeg_encoder.h"

namespace ceilsim::web {

namespace {
using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}
}  // namespace

RenderLoop::RenderLoop(RenderLoopOptions options, FrameHub& hub) : options_(options), hub_(hub) {}

RenderLoop::~RenderLoop() { Stop(); }

void RenderLoop::Start(SessionFactory factory) {
  std::promise<void> started;
  std::future<void> ready = started.get_future();
  thread_ = std::thread([this, factory, &started] { Main(factory, &started); });
  try {
    ready.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

void RenderLoop::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RenderLoop::PushInput(std::vector<gui::InputEvent> events) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    input_.insert(input_.end(), events.begin(), events.end());
  }
  cv_.notify_all();
}

void RenderLoop::Run(const std::function<void(WebSession&)>& task) {
  auto done = std::make_shared<std::promise<void>>();
  std::future<void> result = done->get_future();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_ || !running_) throw std::runtime_error("the render loop is not running");
    tasks_.push_back([task, done](WebSession& s) {
      try {
        task(s);
        done->set_value();
      } catch (...) {
        done->set_exception(std::current_exception());
      }
    });
  }
  cv_.notify_all();
  // A frame takes tens of milliseconds; a task that has not run after this long never will.
  if (result.wait_for(std::chrono::seconds(60)) != std::future_status::ready)
    throw std::runtime_error("the render loop did not answer within 60 s");
  result.get();
}

RenderStats RenderLoop::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void RenderLoop::Main(SessionFactory factory, std::promise<void>* started) {
  std::unique_ptr<WebPlatform> platform;
  std::unique_ptr<gui::GuiContext> gui;
  std::unique_ptr<WebSession> session;
  try {
    platform = std::make_unique<WebPlatform>(options_.width, options_.height);
    gui = std::make_unique<gui::GuiContext>(*platform, 0.0);
    // A blinking caret would change the picture twice a second forever: no idle.
    ImGui::GetIO().ConfigInputTextCursorBlink = false;
    session = factory();
  } catch (...) {
    session.reset();
    gui.reset();
    platform.reset();
    started->set_exception(std::current_exception());
    return;
  }
  running_ = true;
  started->set_value();
  Loop(*platform, *gui, *session);
  // Answer tasks still waiting so no HTTP thread hangs.
  std::deque<std::function<void(WebSession&)>> left;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
    left.swap(tasks_);
  }
  for (auto& t : left) t(*session);
  try {
    session->Shutdown();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ceilsim serve: while shutting the session down: %s\n", e.what());
  }
  session.reset();
  gui.reset();
  platform.reset();
}

namespace {
// A held key repeats and a held button drags: ImGui needs frames while either lasts.
bool InputHeld() {
  const ImGuiIO& io = ImGui::GetIO();
  for (bool down : io.MouseDown)
    if (down) return true;
  for (bool down : io.KeysDown)
    if (down) return true;
  return false;
}
}  // namespace

void RenderLoop::Loop(WebPlatform& platform, gui::GuiContext& gui, WebSession& session) {
  JpegEncoder encoder(options_.jpeg_quality);
  gui::RgbaImage frame, published;
  int settle = options_.settle_frames;  // the first frames: render the initial picture
  const auto min_interval = std::chrono::duration<double>(1.0 / options_.max_fps);
  Clock::time_point last_frame = Clock::now() - std::chrono::seconds(1);
  for (;;) {
    std::vector<gui::InputEvent> input;
    std::deque<std::function<void(WebSession&)>> tasks;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const bool want_frame = settle > 0 || !gui.feeder().Idle() || session.Busy() || InputHeld();
      auto wake = [&] { return stop_ || !input_.empty() || !tasks_.empty(); };
      if (want_frame) {
        // Pace to max_fps, but wake early for input so the next frame sees it.
        cv_.wait_until(lock, last_frame + std::chrono::duration_cast<Clock::duration>(min_interval),
                       [&] { return stop_; });
      } else {
        cv_.wait(lock, wake);
      }
      if (stop_) return;
      input.swap(input_);
      tasks.swap(tasks_);
    }
    for (auto& t : tasks) t(session);
    if (!tasks.empty()) settle = options_.settle_frames;
    if (!input.empty()) {
      for (const auto& e : input) platform.PushEvent(e);
      settle = options_.settle_frames;
    }

    const auto t0 = Clock::now();
    last_frame = t0;
    try {
      gui.Frame([&] { session.Widgets(); }, &frame);
    } catch (const std::exception& e) {
      // A UI that throws must not take the server down; the next frame starts clean.
      std::fprintf(stderr, "ceilsim serve: UI frame failed: %s\n", e.what());
      ImGui::ErrorCheckEndFrameRecover(nullptr);
      ImGui::EndFrame();
      continue;
    }
    const double render_ms = MsSince(t0);
    // Events the feeder held back (a second click in the same frame) need more frames.
    if (!gui.feeder().Idle()) settle = options_.settle_frames;
    else if (settle > 0) --settle;

    const bool changed = frame.width != published.width || frame.height != published.height ||
                         std::memcmp(frame.pixels.data(), published.pixels.data(), frame.pixels.size()) != 0;
    double encode_ms = 0.0;
    if (changed) {
      const auto t1 = Clock::now();
      std::string jpeg = encoder.Encode(frame);
      encode_ms = MsSince(t1);
      hub_.Publish(frame.width, frame.height, std::move(jpeg));
      std::swap(published, frame);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.frames_rendered;
    if (changed) ++stats_.frames_published;
    stats_.last_render_ms = render_ms;
    if (changed) stats_.last_encode_ms = encode_ms;
    stats_.width = published.width;
    stats_.height = published.height;
  }
}

}  // namespace ceilsim::web
