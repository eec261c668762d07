#include "gui/platform_osmesa.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace ceilsim::gui {

struct PlatformOsmesa::Impl {
  OSMesaContext context = nullptr;
  int width = 0, height = 0;
  std::vector<uint8_t> buffer;
  uint64_t frames = 0;
  mutable std::mutex mutex;  // guards `pending` and `close`
  std::vector<InputEvent> pending;
  bool close = false;

  void MakeCurrent() {
    buffer.assign(size_t(width) * height * 4, 0);
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                               std::to_string(height));
  }
};

PlatformOsmesa::PlatformOsmesa(int width, int height) : impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->context == nullptr)
    throw std::runtime_error("OSMesa could not create an OpenGL 3.3 core context");
  impl_->width = width;
  impl_->height = height;
  impl_->MakeCurrent();
}

PlatformOsmesa::~PlatformOsmesa() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

Platform::GlProc PlatformOsmesa::GetProcAddress(const char* name) const {
  return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name));
}

void PlatformOsmesa::FramebufferSize(int* width, int* height) const {
  *width = impl_->width;
  *height = impl_->height;
}

void PlatformOsmesa::PushEvent(const InputEvent& e) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->pending.push_back(e);
}

void PlatformOsmesa::RequestClose() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->close = true;
}

void PlatformOsmesa::PollEvents(std::vector<InputEvent>* out) {
  std::vector<InputEvent> events;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    events.swap(impl_->pending);
  }
  for (const InputEvent& e : events) {
    if (e.type == InputEvent::Type::kResize && e.width > 0 && e.height > 0 &&
        (e.width != impl_->width || e.height != impl_->height)) {
      impl_->width = e.width;
      impl_->height = e.height;
      impl_->MakeCurrent();
    }
    out->push_back(e);
  }
}

void PlatformOsmesa::Present() {
  // glFinish through OSMesa's own entry point keeps this file free of the GL loader.
  using FinishFn = void (*)();
  static FinishFn finish = reinterpret_cast<FinishFn>(OSMesaGetProcAddress("glFinish"));
  if (finish) finish();
  ++impl_->frames;
}

bool PlatformOsmesa::ShouldClose() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->close;
}

double PlatformOsmesa::Time() const { return double(impl_->frames) / 60.0; }

}  // namespace ceilsim::gui
