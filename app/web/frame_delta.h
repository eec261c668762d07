#pragma once
// Delta frames (docs/web.md "Delta frames"): the 16 x 16 pixel tiles where a frame differs
// from another, the rectangles that cover them, and the atlas image that carries those
// rectangles' pixels packed together, to be sent as one small JPEG instead of a whole frame.
#include <cstdint>
#include <vector>

#include "gui/platform.h"

namespace ceilsim::web {

constexpr int kTile = 16;  // a JPEG 4:2:0 MCU; atlas places keep the frame's 8 x 8 block grid

// One rectangle of a delta: frame pixels [x, x + w) x [y, y + h) travel at (ax, ay) in the atlas.
struct DeltaRect {
  int x = 0, y = 0, w = 0, h = 0, ax = 0, ay = 0;
  bool operator==(const DeltaRect& o) const {
    return x == o.x && y == o.y && w == o.w && h == o.h && ax == o.ax && ay == o.ay;
  }
};

// Changed tiles of a width x height frame, row-major, ceil(width / 16) x ceil(height / 16).
struct TileMap {
  int width = 0, height = 0, cols = 0, rows = 0;
  std::vector<uint8_t> dirty;
  void Reset(int frame_width, int frame_height);  // all clean
  bool Any() const;
  // Pixels the dirty tiles cover (edge tiles clipped to the frame), as a fraction of the frame.
  double AreaFraction() const;
};

// Marks (ORs into `map`, sized for them) the tiles where a and b differ; a and b have one size.
// Returns whether any pixel differs.
bool MarkChangedTiles(const gui::RgbaImage& a, const gui::RgbaImage& b, TileMap* map);

// Rectangles covering the dirty tiles: runs of tiles along each tile row, a run merged into the
// one above when it spans the same columns; clipped to the frame. Each gets its place in an
// atlas as wide as the frame rounded up to 16, packed in shelves left to right, top to bottom,
// at multiples of 16. `atlas_height` receives the atlas's height (a multiple of 16).
std::vector<DeltaRect> PackDirtyTiles(const TileMap& map, int* atlas_height);

// The atlas: rectangle i's pixels of `frame` at (ax, ay); the rest black.
gui::RgbaImage BuildAtlas(const gui::RgbaImage& frame, const std::vector<DeltaRect>& rects,
                          int atlas_height);

}  // namespace ceilsim::web
