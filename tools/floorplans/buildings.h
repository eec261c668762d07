#pragma once
// The building corpus (issue 13; docs/world.md "The building corpus"): five buildings drawn from
// seeds the way a SLAM system's map looks (ROS map_server trinary PGM: occupied, free, unknown;
// ragged wall faces, one-cell gaps, clutter), written as map_server YAML + PGM:
//   warehouse  32 x 52 m at 5 cm: racks in long aisles, cross aisles, pillars, pallets
//   office     44 x 22 m at 4 cm: two corridors joined at both ends, >= 20 rooms off them
//   corridor   72 x 12 m at 5 cm: one 2 m corridor 68 m long with rooms either side
//   open_hall  36 x 34 m at 5 cm: pillars 7-9 m apart; the walls are > 8 m (the camera's range)
//              from the middle
//   house      14 x 11 m at 3 cm: rooms off a hall, furniture as low voxel objects (the map
//              shows their footprints free, as a laser above them would)
// Deterministic: the same name and seed give the same bytes.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ceilsim::buildings {

enum Cell : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

// A furniture piece: a box standing on the floor (metres, world frame).
struct Box {
  double x0, y0, x1, y1, height;
  std::string what;
};

struct Building {
  std::string name, what;
  unsigned seed = 0;
  double resolution = 0.05;           // m per cell
  double origin_x = 0, origin_y = 0;  // world position of the image's bottom-left corner
  int cols = 0, rows = 0;
  std::vector<uint8_t> cells;  // iy = 0 south, Cell values
  // What the plan holds, for the tests: each room or region's rectangle (x0, y0, x1, y1 metres,
  // world frame), the corridors' rectangles, the building's outer rectangle.
  std::vector<std::array<double, 4>> rooms, corridors;
  std::array<double, 4> outline{};
  std::vector<Box> furniture;
  int through_gaps = 0;  // one-cell holes through interior walls (narrower than any robot)

  uint8_t& at(int ix, int iy) { return cells[size_t(iy) * size_t(cols) + size_t(ix)]; }
  uint8_t at(int ix, int iy) const { return cells[size_t(iy) * size_t(cols) + size_t(ix)]; }
};

// The corpus's names, in order.
const std::vector<std::string>& Names();
// Draws one building; throws std::invalid_argument for an unknown name.
Building Make(const std::string& name, unsigned seed);
// The seed each corpus building is drawn with.
unsigned DefaultSeed(const std::string& name);
// Writes DIR/NAME.yaml and DIR/NAME.pgm (and DIR/NAME_furniture/*.pgm slices); false on an
// I/O error (reported on stderr).
bool Write(const Building& b, const std::string& dir);

}  // namespace ceilsim::buildings
