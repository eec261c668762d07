#pragma once
// Off-screen platform: an OSMesa (llvmpipe) OpenGL 3.3 core context rendering into memory. No
// display, no GPU. Input comes from PushEvent (scripts, tests, a network front end), which may
// be called from any thread; everything else belongs to the thread that created it.
#include <memory>
#include <mutex>

#include "gui/platform.h"

namespace ceilsim::gui {

class PlatformOsmesa : public Platform {
 public:
  // Throws std::runtime_error when OSMesa cannot create a 3.3 core context.
  PlatformOsmesa(int width, int height);
  ~PlatformOsmesa() override;
  PlatformOsmesa(const PlatformOsmesa&) = delete;
  PlatformOsmesa& operator=(const PlatformOsmesa&) = delete;

  GlProc GetProcAddress(const char* name) const override;
  void FramebufferSize(int* width, int* height) const override;
  void PollEvents(std::vector<InputEvent>* out) override;
  void Present() override;
  bool ShouldClose() const override;
  // A fixed clock: 1/60 s per presented frame, so snapshots are deterministic.
  double Time() const override;
  std::string Name() const override { return "osmesa"; }

  // Queues an event for the next PollEvents; a kResize event resizes the buffer there.
  void PushEvent(const InputEvent& e);
  void RequestClose();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ceilsim::gui
