#pragma once
// The platform layer: what the UI needs from wherever it runs. A platform owns a current
// OpenGL 3.3 core context, reports the framebuffer size and hands over input events; the UI
// never learns whether it is a desktop window (PlatformGlfw), an off-screen buffer
// (PlatformOsmesa) or a browser feeding events over the network (a later platform).
#include <cstdint>
#include <string>
#include <vector>

namespace ceilsim::gui {

// Key codes: GLFW's values (printable keys are their upper-case ASCII code), so that a third
// platform can map its own key names onto the same table (docs/gui.md "Keys").
namespace key {
constexpr int kSpace = 32, kApostrophe = 39, kComma = 44, kMinus = 45, kPeriod = 46, kSlash = 47;
constexpr int k0 = 48, k9 = 57, kA = 65, kZ = 90;
constexpr int kEscape = 256, kEnter = 257, kTab = 258, kBackspace = 259, kInsert = 260,
              kDelete = 261, kRight = 262, kLeft = 263, kDown = 264, kUp = 265, kPageUp = 266,
              kPageDown = 267, kHome = 268, kEnd = 269, kKeypadEnter = 335, kLeftShift = 340,
              kLeftControl = 341, kLeftAlt = 342, kLeftSuper = 343, kRightShift = 344,
              kRightControl = 345, kRightAlt = 346, kRightSuper = 347;
constexpr int kCount = 512;
// Parses a key name ("W", "Enter", "Escape", "Left", ...); returns -1 when unknown.
int FromName(const std::string& name);
}  // namespace key
namespace mod {
constexpr int kShift = 1, kControl = 2, kAlt = 4, kSuper = 8;
}

struct InputEvent {
  enum class Type { kMouseMove, kMouseButton, kWheel, kKey, kText, kResize, kClose };
  Type type = Type::kMouseMove;
  double x = 0.0, y = 0.0;    // kMouseMove: position in framebuffer pixels; kWheel: offsets
  int button = 0;             // kMouseButton: 0 left, 1 right, 2 middle
  bool down = false;          // kMouseButton, kKey
  int key = 0;                // kKey: a key:: code
  int mods = 0;               // kKey, kMouseButton: mod:: bits
  uint32_t codepoint = 0;     // kText: one Unicode code point
  int width = 0, height = 0;  // kResize: new framebuffer size

  static InputEvent MouseMove(double x, double y);
  static InputEvent MouseButton(int button, bool down, int mods = 0);
  static InputEvent Wheel(double dx, double dy);
  static InputEvent Key(int key, bool down, int mods = 0);
  static InputEvent Text(uint32_t codepoint);
  static InputEvent Resize(int width, int height);
};

// A frame read back from the GL framebuffer: RGBA8, row 0 at the TOP.
struct RgbaImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // 4 bytes a pixel
  const uint8_t* at(int x, int y) const { return &pixels[(size_t(y) * width + x) * 4]; }
};

class Platform {
 public:
  using GlProc = void (*)();
  virtual ~Platform() = default;

  // The context's function loader (the GL 3.3 context is current after construction).
  virtual GlProc GetProcAddress(const char* name) const = 0;
  virtual void FramebufferSize(int* width, int* height) const = 0;
  // Moves every event that arrived since the last call to the end of `out`.
  virtual void PollEvents(std::vector<InputEvent>* out) = 0;
  // Shows the frame just rendered (swap on the desktop; glFinish off-screen).
  virtual void Present() = 0;
  virtual bool ShouldClose() const = 0;
  // Seconds since some fixed point (frame timing; off-screen platforms may return a fixed
  // clock for determinism).
  virtual double Time() const = 0;
  virtual std::string Name() const = 0;
};

// Reads the currently bound framebuffer (call after rendering, before Present) as RGBA, top row
// first. Needs the GL functions loaded (gl_loader.h).
RgbaImage ReadFrame(int width, int height);
// Writes an RGBA image as PNG; throws InputError when the file cannot be written.
void WritePng(const std::string& path, const RgbaImage& image);

}  // namespace ceilsim::gui
