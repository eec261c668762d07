#include "gui/platform.h"

#include <stb_image_write.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "gui/gl_loader.h"

namespace ceilsim::gui {

int key::FromName(const std::string& name) {
  std::string n = name;
  for (char& c : n) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (n.size() == 1) {
    const char c = n[0];
    if ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return c;
  }
  static const std::map<std::string, int> names = {
      {"SPACE", kSpace},       {"ESCAPE", kEscape},     {"ESC", kEscape},      {"ENTER", kEnter},
      {"RETURN", kEnter},      {"TAB", kTab},           {"BACKSPACE", kBackspace},
      {"INSERT", kInsert},     {"DELETE", kDelete},     {"RIGHT", kRight},     {"LEFT", kLeft},
      {"DOWN", kDown},         {"UP", kUp},             {"PAGEUP", kPageUp},   {"PAGEDOWN", kPageDown},
      {"HOME", kHome},         {"END", kEnd},           {"SHIFT", kLeftShift}, {"CONTROL", kLeftControl},
      {"CTRL", kLeftControl},  {"ALT", kLeftAlt},       {"SUPER", kLeftSuper}, {"MINUS", kMinus},
      {"PERIOD", kPeriod},     {"COMMA", kComma},       {"SLASH", kSlash},     {"KEYPADENTER", kKeypadEnter}};
  auto it = names.find(n);
  return it == names.end() ? -1 : it->second;
}

InputEvent InputEvent::MouseMove(double x, double y) {
  InputEvent e;
  e.type = Type::kMouseMove;
  e.x = x;
  e.y = y;
  return e;
}
InputEvent InputEvent::MouseButton(int button, bool down, int mods) {
  InputEvent e;
  e.type = Type::kMouseButton;
  e.button = button;
  e.down = down;
  e.mods = mods;
  return e;
}
InputEvent InputEvent::Wheel(double dx, double dy) {
  InputEvent e;
  e.type = Type::kWheel;
  e.x = dx;
  e.y = dy;
  return e;
}
InputEvent InputEvent::Key(int k, bool down, int mods) {
  InputEvent e;
  e.type = Type::kKey;
  e.key = k;
  e.down = down;
  e.mods = mods;
  return e;
}
InputEvent InputEvent::Text(uint32_t codepoint) {
  InputEvent e;
  e.type = Type::kText;
  e.codepoint = codepoint;
  return e;
}
InputEvent InputEvent::Resize(int width, int height) {
  InputEvent e;
  e.type = Type::kResize;
  e.width = width;
  e.height = height;
  return e;
}

RgbaImage ReadFrame(int width, int height) {
  RgbaImage img;
  img.width = width;
  img.height = height;
  img.pixels.resize(size_t(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
  // GL's rows run bottom to top; flip so row 0 is the top.
  const size_t stride = size_t(width) * 4;
  std::vector<uint8_t> row(stride);
  for (int y = 0; y < height / 2; ++y) {
    uint8_t* a = &img.pixels[size_t(y) * stride];
    uint8_t* b = &img.pixels[size_t(height - 1 - y) * stride];
    std::memcpy(row.data(), a, stride);
    std::memcpy(a, b, stride);
    std::memcpy(b, row.data(), stride);
  }
  for (size_t i = 3; i < img.pixels.size(); i += 4) img.pixels[i] = 255;  // opaque PNGs
  return img;
}

void WritePng(const std::string& path, const RgbaImage& image) {
  std::vector<uint8_t> rgb(size_t(image.width) * image.height * 3);
  for (size_t i = 0, n = size_t(image.width) * image.height; i < n; ++i)
    std::memcpy(&rgb[i * 3], &image.pixels[i * 4], 3);
  stbi_write_png_compression_level = 9;
  WritePng8(path, image.width, image.height, 3, rgb.data(), image.width * 3);
}

}  // namespace ceilsim::gui
