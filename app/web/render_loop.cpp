#include "web/render_loop.h"

#include <imgui.h>
#include <imgui_internal.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "web/frame_delta.h"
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
// replaces a frame not yet started (latest frame wins). Each frame is compared with the last
// one published: the same picture is dropped; a changed one goes out whole (the first, a new
// size, while a whole viewer is connected, or when the tiles changed since the last whole frame
// cover more than kMaxDeltaArea of it or need more than kMaxDeltaRects rectangles), else as a
// delta carrying every tile changed since the last whole frame (docs/web.md "Delta frames").
class RenderLoop::Encoder {
 public:
  static constexpr double kMaxDeltaArea = 0.5;
  static constexpr size_t kMaxDeltaRects = 256;
  static constexpr double kSettleArea = 0.1;

  Encoder(int quality, FrameHub& hub, RenderStats& stats, std::mutex& stats_mutex)
      : whole_jpeg_(quality),
        atlas_jpeg_(quality, /*full_chroma=*/true),
        hub_(hub),
        stats_(stats),
        stats_mutex_(stats_mutex),
        thread_([this] { Main(); }) {}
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
  // Publishes the last picture again as a whole frame unless the last publication was whole;
  // with `if_large` only when the tiles changed since the last whole frame cover kSettleArea of
  // the frame or more (the loop asks so when it goes idle: the next deltas start small).
  void RequestWhole(bool if_large) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (request_ == Request::kNone || !if_large)
        request_ = if_large ? Request::kIfLarge : Request::kAlways;
    }
    cv_.notify_all();
  }

 private:
  enum class Request { kNone, kIfLarge, kAlways };

  void Main() {
    gui::RgbaImage work;
    for (;;) {
      bool have_frame = false;
      Request request = Request::kNone;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || has_pending_ || request_ != Request::kNone; });
        if (stop_) return;
        if (has_pending_) std::swap(work, pending_), have_frame = true;
        has_pending_ = false;
        std::swap(request, request_);
      }
      try {
        if (have_frame) EncodeChange(&work);
        if (request != Request::kNone && !last_.pixels.empty() && !last_whole_ &&
            (request == Request::kAlways || since_whole_.AreaFraction() >= kSettleArea))
          PublishWhole(last_);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "ceilsim serve: %s\n", e.what());
      }
    }
  }

  // `frame` against last_: nothing when equal, else a whole frame or a delta; then it is last_.
  void EncodeChange(gui::RgbaImage* frame) {
    const bool resized =
        frame->width != last_.width || frame->height != last_.height || last_.pixels.empty();
    if (!resized && !MarkChangedTiles(last_, *frame, &since_whole_)) return;  // the same picture
    std::swap(last_, *frame);
    std::vector<DeltaRect> rects;
    int atlas_height = 0;
    bool whole = resized || hub_.whole_viewers() > 0 || since_whole_.AreaFraction() > kMaxDeltaArea;
    if (!whole) {
      rects = PackDirtyTiles(since_whole_, &atlas_height);
      whole = rects.size() > kMaxDeltaRects;
    }
    if (whole) {
      PublishWhole(last_);
      return;
    }
    const auto t0 = Clock::now();
    std::string jpeg = atlas_jpeg_.Encode(BuildAtlas(last_, rects, atlas_height));
    const double ms = MsSince(t0), area = since_whole_.AreaFraction();
    if (!hub_.PublishDelta(last_.width, last_.height, std::move(jpeg), std::move(rects))) {
      PublishWhole(last_);  // no whole frame of this size out yet
      return;
    }
    last_whole_ = false;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.frames_published;
    ++stats_.delta_frames;
    stats_.last_encode_ms = ms;
    stats_.last_area_percent = 100.0 * area;
  }

  void PublishWhole(const gui::RgbaImage& frame) {
    const auto t0 = Clock::now();
    std::string jpeg = whole_jpeg_.Encode(frame);
    const double ms = MsSince(t0);
    hub_.Publish(frame.width, frame.height, std::move(jpeg));
    since_whole_.Reset(frame.width, frame.height);
    last_whole_ = true;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.frames_published;
    stats_.last_encode_ms = ms;
    stats_.last_area_percent = 100.0;
  }

  JpegEncoder whole_jpeg_, atlas_jpeg_;
  FrameHub& hub_;
  RenderStats& stats_;
  std::mutex& stats_mutex_;
  gui::RgbaImage last_;  // the picture last published (encoder thread only)
  TileMap since_whole_;  // tiles changed since the last whole frame
  bool last_whole_ = false;
  std::mutex mutex_;  // guards the members below
  std::condition_variable cv_;
  gui::RgbaImage pending_;
  bool has_pending_ = false, stop_ = false;
  Request request_ = Request::kNone;
  std::thread thread_;
};

void RenderLoop::Loop(WebPlatform& platform, gui::GuiContext& gui, WebSession& session) {
  Encoder encoder(options_.jpeg_quality, hub_, stats_, mutex_);
  // A viewer that takes whole frames only gets the picture whole at once.
  hub_.SetWholeRequest([&encoder] { encoder.RequestWhole(false); });
  struct Unhook {
    FrameHub& hub;
    ~Unhook() { hub.SetWholeRequest(nullptr); }  // before the encoder goes
  } unhook{hub_};
  gui::RgbaImage frame;
  int settle = options_.settle_frames;  // the first frames: render the initial picture
  bool idle = false;
  const auto min_interval = std::chrono::duration<double>(1.0 / options_.max_fps);
  Clock::time_point last_frame = Clock::now() - std::chrono::seconds(1);
  for (;;) {
    std::vector<gui::InputEvent> input;
    std::deque<std::function<void(WebSession&)>> tasks;
    const bool want_frame = settle > 0 || !gui.feeder().Idle() || session.Busy() || InputHeld();
    if (!want_frame && !idle) encoder.RequestWhole(/*if_large=*/true);  // going idle
    idle = !want_frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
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
    if (!gui.feeder().Idle())
      settle = options_.settle_frames;
    else if (settle > 0)
      --settle;

    const int width = frame.width, height = frame.height;
    encoder.Submit(&frame);  // the encoder drops it if the picture did not change
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.frames_rendered;
    stats_.last_render_ms = render_ms;
    stats_.width = width;
    stats_.height = height;
  }
}

}  // namespace ceilsim::web
