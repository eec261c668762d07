// bench_gui [--size 1280x800] [--frames 15]: median whole-UI frame time at the given size under
// OSMesa (llvmpipe) with 100 k and 1 M map points: an idle frame (nothing changed), a frame
// whose 3D view is redrawn (the view moved), the 3D redraw alone, and the map upload
// (decimation + normals-free buffers) that follows a map change.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "ceilsim/mapping/point_map.h"
#include "gui/gui_context.h"
#include "gui/platform_osmesa.h"
#include "gui/ui_app.h"

using namespace ceilsim;
using namespace ceilsim::gui;

namespace {
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
// Process CPU time (all threads, llvmpipe's included) in milliseconds: on a shared, loaded
// machine wall time overstates what the UI costs; CPU time / cores bounds it from below.
double CpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}
double Ms(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
}

// Fills the map with about n points on a 3 cm lattice of horizontal layers over the world.
void FillMap(PointMap& map, const World& w, size_t n) {
  map.Clear();
  const double s = 0.03;
  const int nx = int(w.Extent().x() / s), ny = int(w.Extent().y() / s);
  const size_t per_layer = size_t(nx) * ny;
  const int layers = int((n + per_layer - 1) / per_layer);
  size_t added = 0;
  for (int k = 0; k < layers && added < n; ++k)
    for (int j = 0; j < ny && added < n; ++j)
      for (int i = 0; i < nx && added < n; ++i, ++added)
        map.Insert(Eigen::Vector3d(w.origin.x() + (i + 0.5) * s, w.origin.y() + (j + 0.5) * s,
                                   w.floor + 0.1 + k * (w.ceiling - w.floor - 0.2) / std::max(1, layers - 1)),
                   1 + uint32_t(i % 7));
}
}  // namespace

int main(int argc, char** argv) {
  int width = 1280, height = 800, frames = 15;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--size")) std::sscanf(argv[i + 1], "%dx%d", &width, &height);
    if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(argv[i + 1]);
  }
  PlatformOsmesa platform(width, height);
  GuiContext context(platform, 1.0 / 30.0);
  UiApp app(DefaultScenario());
  const auto frame = [&] { context.Frame([&] { app.Draw(); }); };
  std::printf("size %dx%d, %d frames each, max %zu points drawn\n", width, height, frames, app.max_display_points);
  for (size_t n : {size_t(100000), size_t(1000000)}) {
    // The simulation's map is not const (it is owned through a unique_ptr); the UI only reads
    // it, so the benchmark fills it directly instead of running the tour for minutes.
    PointMap& map = const_cast<PointMap&>(app.sim->map());
    FillMap(map, app.sim->world(), n);
    ++app.map_version;
    auto t0 = std::chrono::steady_clock::now();
    frame();  // uploads
    const double upload_frame = Ms(t0);
    for (int i = 0; i < 3; ++i) frame();
    std::vector<double> idle, moved, redraw, idle_cpu, moved_cpu;
    for (int i = 0; i < frames; ++i) {
      t0 = std::chrono::steady_clock::now();
      const double c0 = CpuMs();
      frame();
      idle.push_back(Ms(t0));
      idle_cpu.push_back(CpuMs() - c0);
    }
    for (int i = 0; i < frames; ++i) {
      app.orbit.yaw += 0.05f;
      ++app.view_version;
      t0 = std::chrono::steady_clock::now();
      const double c0 = CpuMs();
      frame();
      moved.push_back(Ms(t0));
      moved_cpu.push_back(CpuMs() - c0);
      redraw.push_back(app.last_redraw_ms);
    }
    std::printf("%zu map points (%zu drawn): idle frame %.1f ms (CPU %.1f ms), frame with 3D redraw %.1f ms "
                "(CPU %.1f ms), 3D redraw %.1f ms, frame after a map change %.1f ms\n",
                map.NumPoints(), app.map_view->drawn_points(), Median(idle), Median(idle_cpu), Median(moved),
                Median(moved_cpu), Median(redraw), upload_frame);
  }
  return 0;
}
