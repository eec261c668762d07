#include "web/frame_delta.h"

#include <algorithm>
#include <cstring>

namespace ceilsim::web {

void TileMap::Reset(int frame_width, int frame_height) {
  width = frame_width;
  height = frame_height;
  cols = (frame_width + kTile - 1) / kTile;
  rows = (frame_height + kTile - 1) / kTile;
  dirty.assign(size_t(cols) * rows, 0);
}

bool TileMap::Any() const { return std::find(dirty.begin(), dirty.end(), 1) != dirty.end(); }

double TileMap::AreaFraction() const {
  if (width <= 0 || height <= 0) return 0.0;
  double area = 0.0;
  for (int ty = 0; ty < rows; ++ty)
    for (int tx = 0; tx < cols; ++tx)
      if (dirty[size_t(ty) * cols + tx])
        area += double(std::min(kTile, width - tx * kTile)) * std::min(kTile, height - ty * kTile);
  return area / (double(width) * height);
}

bool MarkChangedTiles(const gui::RgbaImage& a, const gui::RgbaImage& b, TileMap* map) {
  if (map->width != a.width || map->height != a.height) map->Reset(a.width, a.height);
  const size_t stride = size_t(a.width) * 4;
  bool any = false;
  for (int y = 0; y < a.height; ++y) {
    const uint8_t* ra = a.pixels.data() + y * stride;
    const uint8_t* rb = b.pixels.data() + y * stride;
    if (std::memcmp(ra, rb, stride) == 0) continue;  // most rows of most frames
    any = true;
    uint8_t* marks = &map->dirty[size_t(y / kTile) * map->cols];
    for (int tx = 0; tx < map->cols; ++tx) {
      if (marks[tx]) continue;
      const int x0 = tx * kTile, w = std::min(kTile, a.width - x0);
      if (std::memcmp(ra + x0 * 4, rb + x0 * 4, size_t(w) * 4) != 0) marks[tx] = 1;
    }
  }
  return any;
}

std::vector<DeltaRect> PackDirtyTiles(const TileMap& map, int* atlas_height) {
  std::vector<DeltaRect> rects;
  struct Run {
    int begin, end;  // tile columns [begin, end)
    size_t rect;     // the rectangle it extends
  };
  std::vector<Run> above, here;
  for (int ty = 0; ty < map.rows; ++ty) {
    here.clear();
    const uint8_t* marks = &map.dirty[size_t(ty) * map.cols];
    for (int tx = 0; tx < map.cols;) {
      if (!marks[tx]) {
        ++tx;
        continue;
      }
      int end = tx;
      while (end < map.cols && marks[end]) ++end;
      auto same = std::find_if(above.begin(), above.end(),
                               [&](const Run& r) { return r.begin == tx && r.end == end; });
      if (same != above.end()) {
        rects[same->rect].h += kTile;
        here.push_back({tx, end, same->rect});
      } else {
        rects.push_back({tx * kTile, ty * kTile, (end - tx) * kTile, kTile, 0, 0});
        here.push_back({tx, end, rects.size() - 1});
      }
      tx = end;
    }
    std::swap(above, here);
  }
  const int atlas_width = map.cols * kTile;
  int x = 0, y = 0, shelf = 0;
  for (DeltaRect& r : rects) {
    const int w = r.w, h = r.h;  // multiples of 16 until clipped below
    if (x + w > atlas_width) x = 0, y += shelf, shelf = 0;
    r.ax = x, r.ay = y;
    x += w;
    shelf = std::max(shelf, h);
    r.w = std::min(r.w, map.width - r.x);
    r.h = std::min(r.h, map.height - r.y);
  }
  *atlas_height = y + shelf;
  return rects;
}

gui::RgbaImage BuildAtlas(const gui::RgbaImage& frame, const std::vector<DeltaRect>& rects,
                          int atlas_height) {
  gui::RgbaImage atlas;
  atlas.width = (frame.width + kTile - 1) / kTile * kTile;
  atlas.height = atlas_height;
  atlas.pixels.assign(size_t(atlas.width) * atlas.height * 4, 0);
  for (const DeltaRect& r : rects)
    for (int row = 0; row < r.h; ++row)
      std::memcpy(&atlas.pixels[(size_t(r.ay + row) * atlas.width + r.ax) * 4],
                  frame.at(r.x, r.y + row), size_t(r.w) * 4);
  return atlas;
}

}  // namespace ceilsim::web
