// Environment panel: the world from above (walls, floor height shading, object footprints),
// the true and the estimated pose with their trails, the camera's field-of-view wedge and,
// when toggled, the map's cells. Wheel zooms about the mouse, dragging pans, a click sets a goal
// or kidnaps the robot (Controls: "Click"); "Follow" keeps the robot at the canvas centre
// (zooming then scales about the robot) until the view is dragged; "Fit" shows the whole world.
//
// Fit rule (tests rely on it): when the view is reset, the world's extent is centred in the
// canvas at 0.95 * min(canvas_w / extent_x, canvas_h / extent_y) pixels per metre.
#include <algorithm>
#include <cmath>
#include <set>

#include "ceilsim/core/pose.h"
#include "ceilsim/mapping/point_map.h"
#include "gui/ui_app.h"

namespace ceilsim::gui {

namespace {

// RGBA of the world seen from above, row 0 = the northern edge (iy = rows - 1).
std::vector<uint8_t> WorldImage(const World& w) {
  std::vector<uint8_t> rgba(size_t(w.cols) * w.rows * 4);
  float lo = 0, hi = 0;
  if (!w.floor_offset.empty()) {
    lo = *std::min_element(w.floor_offset.begin(), w.floor_offset.end());
    hi = *std::max_element(w.floor_offset.begin(), w.floor_offset.end());
  }
  std::vector<uint8_t> object(size_t(w.cols) * w.rows, 0);
  for (const VoxelObject& o : w.objects)
    for (int iy = 0; iy < o.ny; ++iy)
      for (int ix = 0; ix < o.nx; ++ix) {
        bool any = false;
        for (int k = 0; k < o.nz && !any; ++k) any = o.Filled(ix, iy, k);
        if (!any) continue;
        // Every grid cell the voxel's footprint touches.
        const double x0 = o.position.x() + ix * o.voxel, y0 = o.position.y() + iy * o.voxel;
        const Eigen::Vector2i a = w.CellOf(x0 + 1e-9, y0 + 1e-9);
        const Eigen::Vector2i b = w.CellOf(x0 + o.voxel - 1e-9, y0 + o.voxel - 1e-9);
        for (int cy = a.y(); cy <= b.y(); ++cy)
          for (int cx = a.x(); cx <= b.x(); ++cx)
            if (w.InGrid(cx, cy)) object[size_t(cy) * w.cols + cx] = 1;
      }
  for (int j = 0; j < w.rows; ++j) {
    const int iy = w.rows - 1 - j;
    for (int ix = 0; ix < w.cols; ++ix) {
      uint8_t* p = &rgba[(size_t(j) * w.cols + ix) * 4];
      const size_t c = size_t(iy) * w.cols + ix;
      if (w.wall[c]) {
        p[0] = 225, p[1] = 225, p[2] = 230;
      } else if (object[c]) {
        p[0] = 205, p[1] = 125, p[2] = 60;
      } else {
        const float t =
            (hi > lo && !w.floor_offset.empty()) ? (w.floor_offset[c] - lo) / (hi - lo) : 0.5f;
        p[0] = uint8_t(28 + 40 * t), p[1] = uint8_t(34 + 50 * t), p[2] = uint8_t(48 + 60 * t);
      }
      p[3] = 255;
    }
  }
  return rgba;
}

void DrawRobot(ImDrawList* dl, const PlanView& v, const PlanarPose& p, double radius, ImU32 color,
               bool filled) {
  const ImVec2 c = v.ToScreen(p.x, p.y);
  const float r = std::max(4.0f, float(radius * v.pixels_per_metre));
  // Heading: a tick from the rim outwards (the disc's centre stays the pose's colour).
  const float dx = std::cos(float(p.yaw)), dy = -std::sin(float(p.yaw));
  if (filled)
    dl->AddCircleFilled(c, r, color, 24);
  else
    dl->AddCircle(c, r, color, 24, 2.0f);
  dl->AddLine(ImVec2(c.x + dx * r, c.y + dy * r), ImVec2(c.x + dx * r * 1.7f, c.y + dy * r * 1.7f),
              color, 2.0f);
}

void DrawTrail(ImDrawList* dl, const PlanView& v, const std::vector<PlanarPose>& trail,
               ImU32 color) {
  if (trail.size() < 2) return;
  std::vector<ImVec2> pts;
  pts.reserve(trail.size());
  for (const PlanarPose& p : trail) pts.push_back(v.ToScreen(p.x, p.y));
  dl->AddPolyline(pts.data(), int(pts.size()), color, 0, 1.5f);
}

}  // namespace

void DrawEnvironmentPanel(UiApp& app) {
  const World& world = app.sim->world();
  if (app.world_texture_version != app.world_version) {
    UploadTexture(&app.world_texture, world.cols, world.rows, WorldImage(world));
    app.world_texture_version = app.world_version;
  }
  PlanView& v = app.plan;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 16.0f);
  size.y = std::max(size.y, 16.0f);
  v.canvas_min = p0;
  v.canvas_size = size;
  const Eigen::Vector2d extent = world.Extent();
  if (v.pixels_per_metre <= 0) {
    v.pixels_per_metre = 0.95 * std::min(size.x / extent.x(), size.y / extent.y());
    v.center = world.origin + extent / 2;
  }
  ImGui::InvisibleButton("environment_canvas", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  ImGui::SetItemAllowOverlap();
  app.Track("Environment canvas");
  const ImGuiIO& io = ImGui::GetIO();
  const bool hovered = ImGui::IsItemHovered();
  if (hovered && io.MouseWheel != 0) {  // zoom about the mouse (about the robot when following)
    const Eigen::Vector2d before = v.ToWorld(io.MousePos);
    v.pixels_per_metre = std::clamp(v.pixels_per_metre * std::pow(1.2, io.MouseWheel), 0.5, 2000.0);
    const Eigen::Vector2d after = v.ToWorld(io.MousePos);
    if (!app.follow_robot) v.center += before - after;
  }
  if (ImGui::IsItemActive() &&
      (ImGui::IsMouseDragging(0, 3.0f) || ImGui::IsMouseDragging(1, 3.0f))) {
    v.center.x() -= io.MouseDelta.x / v.pixels_per_metre;
    v.center.y() += io.MouseDelta.y / v.pixels_per_metre;
    app.plan_dragged = true;
    app.follow_robot = false;
  }
  if (app.follow_robot) v.center = Eigen::Vector2d(app.sim->true_pose().x, app.sim->true_pose().y);
  if (ImGui::IsItemDeactivated()) {
    if (!app.plan_dragged && hovered && ImGui::IsMouseReleased(0)) {
      const Eigen::Vector2d w = v.ToWorld(io.MousePos);
      if (app.click_mode == UiApp::ClickMode::kGoal)
        app.QueueGoal(w.x(), w.y());
      else
        app.Kidnap(w.x(), w.y(), app.sim->true_pose().yaw);
    }
    app.plan_dragged = false;
  }

  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(p0, ImVec2(p0.x + size.x, p0.y + size.y), true);
  dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(12, 12, 16, 255));
  const ImVec2 tl = v.ToScreen(world.origin.x(), world.origin.y() + extent.y());
  const ImVec2 br = v.ToScreen(world.origin.x() + extent.x(), world.origin.y());
  dl->AddImage(TextureId(app.world_texture), tl, br);

  if (app.show_cells) {
    const double L = app.sim->scenario().map.cell_size;
    if (app.cells_version != app.map_version) {
      std::set<std::pair<int, int>> cells;
      for (const MapPoint& m : app.sim->map().Points())
        cells.insert({int(std::floor(m.position.x() / L)), int(std::floor(m.position.y() / L))});
      app.map_cells.assign(cells.begin(), cells.end());
      app.cells_version = app.map_version;
    }
    for (auto [i, j] : app.map_cells)
      dl->AddRect(v.ToScreen(i * L, (j + 1) * L), v.ToScreen((i + 1) * L, j * L),
                  IM_COL32(90, 200, 255, 140));
  }

  DrawExploreOverlay(app, dl);  // the explorer's grid, frontiers and plan (ui_explore.cpp)
  // A lost robot's particles and hypotheses.
  DrawRelocalizationOverlay(app, dl);

  const PlanarPose& truth = app.sim->true_pose();
  if (app.show_fov) {
    const double hfov = app.edit.camera.intrinsics.hfov;
    const double reach = std::min(app.edit.camera.intrinsics.max_range, 3.0);
    const ImVec2 c = v.ToScreen(truth.x, truth.y);
    const ImVec2 a = v.ToScreen(truth.x + reach * std::cos(truth.yaw + hfov / 2),
                                truth.y + reach * std::sin(truth.yaw + hfov / 2));
    const ImVec2 b = v.ToScreen(truth.x + reach * std::cos(truth.yaw - hfov / 2),
                                truth.y + reach * std::sin(truth.yaw - hfov / 2));
    dl->AddTriangleFilled(c, a, b, IM_COL32(60, 220, 90, 40));
    dl->AddTriangle(c, a, b, IM_COL32(60, 220, 90, 120), 1.0f);
  }
  DrawTrail(dl, v, app.sim->true_trail(), kTrueColor);
  DrawTrail(dl, v, app.sim->estimate_trail(), kEstimateColor);
  if (app.goal) {
    const ImVec2 g = v.ToScreen(app.goal->x(), app.goal->y());
    dl->AddLine(ImVec2(g.x - 6, g.y - 6), ImVec2(g.x + 6, g.y + 6), kGoalColor, 2.0f);
    dl->AddLine(ImVec2(g.x - 6, g.y + 6), ImVec2(g.x + 6, g.y - 6), kGoalColor, 2.0f);
  }
  DrawRobot(dl, v, truth, app.edit.robot_radius, kTrueColor, true);
  DrawRobot(dl, v, app.sim->robot().Estimate(), app.edit.robot_radius, kEstimateColor, false);

  // Legend, bottom-left.
  const float lh = ImGui::GetTextLineHeight();
  const ImVec2 lg(p0.x + 8, p0.y + size.y - 3 * lh - 14);
  dl->AddRectFilled(lg, ImVec2(lg.x + 190, lg.y + 3 * lh + 8), IM_COL32(0, 0, 0, 170));
  dl->AddCircleFilled(ImVec2(lg.x + 10, lg.y + 4 + lh / 2), 4, kTrueColor);
  dl->AddText(ImVec2(lg.x + 20, lg.y + 4), IM_COL32_WHITE, "true pose + trail");
  dl->AddCircle(ImVec2(lg.x + 10, lg.y + 4 + lh * 1.5f), 4, kEstimateColor, 12, 2.0f);
  dl->AddText(ImVec2(lg.x + 20, lg.y + 4 + lh), IM_COL32_WHITE, "estimated pose + trail");
  char scale[64];
  std::snprintf(scale, sizeof(scale), "1 m = %.0f px", v.pixels_per_metre);
  dl->AddText(ImVec2(lg.x + 20, lg.y + 4 + 2 * lh), IM_COL32(200, 200, 200, 255), scale);
  dl->PopClipRect();

  // Toggles over the canvas, top-left.
  ImGui::SetCursorScreenPos(ImVec2(p0.x + 6, p0.y + 4));
  ImGui::Checkbox("Map cells", &app.show_cells);
  app.Track("Map cells");
  ImGui::SameLine();
  ImGui::Checkbox("FOV", &app.show_fov);
  app.Track("FOV");
  ImGui::SameLine();
  ImGui::Checkbox("Grid", &app.show_grid);
  app.Track("Grid");
  ImGui::SameLine();
  ImGui::Checkbox("Hypotheses", &app.show_hypotheses);
  app.Track("Hypotheses");
  ImGui::SameLine();
  ImGui::Checkbox("Follow", &app.follow_robot);
  app.Track("Follow");
  ImGui::SameLine();
  if (ImGui::SmallButton("Fit")) {
    v.pixels_per_metre = 0;
    app.follow_robot = false;
  }
  app.Track("Fit");
}

// While the robot is lost: the relocalization filter's particles (at most 3000 drawn, every
// k-th) as dots and its refined hypotheses as discs with a heading tick, the best filled.
void DrawRelocalizationOverlay(UiApp& app, ImDrawList* dl) {
  if (!app.show_hypotheses || !app.reloc_loop || !app.reloc_loop->searching()) return;
  const PlanView& v = app.plan;
  const std::vector<relocalization::Particle>& particles = app.reloc_loop->hypotheses();
  const size_t stride = std::max<size_t>(1, particles.size() / 3000);
  for (size_t i = 0; i < particles.size(); i += stride) {
    const ImVec2 c = v.ToScreen(particles[i].x, particles[i].y);
    dl->AddRectFilled(ImVec2(c.x - 1, c.y - 1), ImVec2(c.x + 1, c.y + 1), kParticleColor);
  }
  const std::vector<PlanarPose>& tracked = app.reloc_loop->tracked();
  for (size_t i = 0; i < tracked.size(); ++i)
    DrawRobot(dl, v, tracked[i], 0.6 * app.edit.robot_radius, kHypothesisColor, i == 0);
}

}  // namespace ceilsim::gui
