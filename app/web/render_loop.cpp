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

// Encodes on its own thread so that the next frame renders while this one is compressed (two
// cores: llvmpipe on one, TurboJPEG on the other). Holds at most one frame: a newer one
// replaces a frame not yet started (latest frame wins).
class RenderLoop::Encoder {
 public:
  Encoder(int quality, FrameHub& hub, RenderStats& stats, std::mutex& stats_mutex)
      : jpeg_(quality), hub_(hub), stats_(stats), stats_mutex_(stats_mutex), thread_([this] { Main(); }) {}
  ~Encoder() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  // Takes the frame's pixels (swaps them out of `frame`).
  void Submit(gui::RgbaImage* frame) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::swap(pending_, *frame);
      has_pending_ = true;
    }
    cv_.notify_all();
  }

 private:
  void Main() {
    gui::RgbaImage work;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || has_pending_; });
        if (stop_) return;
        std::swap(work, pending_);
        has_pending_ = false;
      }
      const auto t0 = Clock::now();
      std::string jpeg;
      try {
        jpeg = jpeg_.Encode(work);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "ceilsim serve: %s\n", e.what());
        continue;
      }
      const double ms = MsSince(t0);
      hub_.Publish(work.width, work.height, std::move(jpeg));
      std::lock_guard<std::mutex> lock(stats_mutex_);
      ++stats_.frames_published;
      stats_.last_encode_ms = ms;
    }
  }

  JpegEncoder jpeg_;
  FrameHub& hub_;
  RenderStats& stats_;
  std::mutex& stats_mutex_;
  std::mutex mutex_;
  std::condition_variable cv_;
  gui::RgbaImage pending_;
  bool has_pending_ = false, stop_ = false;
  std::thread thread_;
};

void RenderLoop::Loop(WebPlatform& platform, gui::GuiContext& gui, WebSession& session) {
  Encoder encoder(options_.jpeg_quality, hub_, stats_, mutex_);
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
        // Pace to max_fps; input that arrives meanwhile goes into the next frame.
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
    if (changed) {
      published = frame;  // kept for the next comparison; `frame` goes to the encoder
      encoder.Submit(&frame);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.frames_rendered;
    stats_.last_render_ms = render_ms;
    stats_.width = published.width;
    stats_.height = published.height;
  }
}

}  // namespace ceilsim::web
