#include "ceilsim/core/canvas.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

#include <cmath>
#include <cstdlib>
#include <vector>

namespace ceilsim {

void Canvas::Put(int x, int y, Rgb c) {
  if (x >= 0 && y >= 0 && x < img_.width && y < img_.height) img_.at(x, y) = c;
}

void Canvas::Rect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) Put(x, y, c);
}

void Canvas::Line(int x0, int y0, int x1, int y1, Rgb c, int thick) {
  const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1, dy = -std::abs(y1 - y0),
            sy = y0 < y1 ? 1 : -1;
  for (int err = dx + dy;;) {
    Rect(x0 - thick / 2, y0 - thick / 2, x0 - thick / 2 + thick, y0 - thick / 2 + thick, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

void Canvas::Dot(int x, int y, Rgb c) {
  for (int v = -3; v <= 3; ++v)
    for (int u = -3; u <= 3; ++u)
      if (u * u + v * v <= 10) Put(x + u, y + v, c);
}

// stb_easy_font emits axis-aligned quads: 4 vertices of (x, y, z float, colour bytes), 64 bytes
// a quad; about 270 bytes a character. The buffer is the call's own (plots may be drawn on
// several threads).
void Canvas::Text(int x, int y, const std::string& s, Rgb c) {
  std::vector<char> buf(300 * s.size() + 64);
  std::string t = s;
  const int quads =
      stb_easy_font_print(float(x), float(y), t.data(), nullptr, buf.data(), int(buf.size()));
  for (int q = 0; q < quads; ++q) {
    const float* v = reinterpret_cast<const float*>(buf.data() + q * 64);
    Rect(int(v[0]), int(v[1]), int(v[8]), int(v[9]), c);
  }
}

int Canvas::TextWidth(const std::string& s) {
  std::string t = s;
  return stb_easy_font_width(t.data());
}

double NiceStep(double range, int ticks) {
  const double raw = range / ticks, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

}  // namespace ceilsim
