// 3D map panel: the map's points (decimated to at most max_display_points, see map_points.h)
// drawn by shaders/points.* into an off-screen framebuffer, plus the current frame's points,
// both trajectories and the robot. Left-drag orbits, right-drag pans, the wheel zooms. The
// framebuffer is redrawn only when the map, the view or the panel size changed.
#include <algorithm>
#include <cmath>

#include "ceilsim/core/pose.h"
#include "ceilsim/mapping/point_map.h"
#include "gui/ui_app.h"

namespace ceilsim::gui {

namespace {

std::vector<Eigen::Vector3f> Trail(const std::vector<PlanarPose>& trail, double z) {
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(trail.size());
  for (const PlanarPose& p : trail) pts.emplace_back(float(p.x), float(p.y), float(z));
  return pts;
}

// A robot marker: a triangle pointing along the heading plus a vertical post to the sensor.
Trajectory3d RobotMarker(const PlanarPose& p, double radius, double height, const Eigen::Vector3f& color) {
  const auto at = [&](double a, double r, double z) {
    return Eigen::Vector3f(float(p.x + r * std::cos(p.yaw + a)), float(p.y + r * std::sin(p.yaw + a)), float(z));
  };
  Trajectory3d t;
  t.color = color;
  const Eigen::Vector3f tip = at(0, radius * 1.6, height), l = at(2.4, radius, height), r = at(-2.4, radius, height);
  t.points = {tip, l, l, r, r, tip, at(0, 0, 0.0), at(0, 0, height)};
  return t;
}

Eigen::Vector3f ToVec(ImU32 c) {
  return Eigen::Vector3f(float(c & 0xFF), float((c >> 8) & 0xFF), float((c >> 16) & 0xFF)) / 255.0f;
}

}  // namespace

void DrawMap3dPanel(UiApp& app) {
  const World& world = app.sim->world();
  if (!app.orbit_fitted) {
    const Eigen::Vector2d c = world.origin + world.Extent() / 2;
    app.orbit.target = Eigen::Vector3f(float(c.x()), float(c.y()), float((world.floor + world.ceiling) / 2));
    app.orbit.distance = float(std::max(2.0, 1.1 * world.Extent().norm()));
    app.orbit.yaw = -1.2f;
    app.orbit.pitch = 0.85f;
    app.orbit_fitted = true;
    ++app.view_version;
  }
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  const int w = std::max(16, int(size.x)), h = std::max(16, int(size.y));
  size = ImVec2(float(w), float(h));

  // Upload what changed.
  const bool need_normals = app.style.color == ColorMode::kNormal;
  const bool confidence = app.style.color == ColorMode::kConfidence;
  if (app.map_uploaded_version != app.map_version || (need_normals && !app.uploaded_normals) ||
      confidence != app.uploaded_confidence) {
    const std::vector<MapPoint> pts = app.sim->map().Points();
    const DisplayPoints d = MakeDisplayPoints(pts, app.max_display_points, need_normals);
    app.map_view->SetPoints(d, confidence);
    app.map_view->SetFramePoints(Decimate(app.sim->last_points_world(), app.max_display_points / 4));
    const double hgt = app.sim->robot().SensorHeight();
    std::vector<Trajectory3d> strips = {{Trail(app.sim->true_trail(), hgt), ToVec(kTrueColor)},
                                        {Trail(app.sim->estimate_trail(), hgt), ToVec(kEstimateColor)}};
    std::vector<Trajectory3d> marks = {
        RobotMarker(app.sim->true_pose(), app.edit.robot_radius, hgt, ToVec(kTrueColor)),
        RobotMarker(app.sim->robot().Estimate(), app.edit.robot_radius, hgt, ToVec(kEstimateColor))};
    app.map_view->SetLines(strips, marks);
    app.map_uploaded_version = app.map_version;
    app.uploaded_normals = need_normals;
    app.uploaded_confidence = confidence;
    ++app.view_version;
  }

  ImGui::InvisibleButton("map3d_canvas", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                                                   ImGuiButtonFlags_MouseButtonMiddle);
  ImGui::SetItemAllowOverlap();
  app.Track("3D canvas");
  const ImGuiIO& io = ImGui::GetIO();
  OrbitCamera& cam = app.orbit;
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(0, 1.0f)) {
    cam.yaw -= io.MouseDelta.x * 0.01f;
    cam.pitch = std::clamp(cam.pitch + io.MouseDelta.y * 0.01f, -1.55f, 1.55f);
    ++app.view_version;
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(1, 1.0f) || ImGui::IsMouseDragging(2, 1.0f))) {
    const Eigen::Matrix4f view = cam.View();
    const Eigen::Vector3f right = view.block<1, 3>(0, 0).transpose(), up = view.block<1, 3>(1, 0).transpose();
    const float k = cam.distance * 2 * std::tan(cam.fov_y / 2) / h;  // metres per pixel at the target
    cam.target += (-io.MouseDelta.x * right + io.MouseDelta.y * up) * k;
    ++app.view_version;
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
    cam.distance = std::clamp(cam.distance * std::pow(0.85f, io.MouseWheel), 0.2f, 500.0f);
    ++app.view_version;
  }

  if (app.view_drawn_version != app.view_version || app.drawn_width != w || app.drawn_height != h) {
    app.last_redraw_ms = app.map_view->Render(w, h, cam, app.style);
    app.view_drawn_version = app.view_version;
    app.drawn_width = w;
    app.drawn_height = h;
  }
  ImGui::GetWindowDrawList()->AddImage(TextureId(app.map_view->texture()), p0, ImVec2(p0.x + w, p0.y + h),
                                       ImVec2(0, 1), ImVec2(1, 0));

  // Controls over the image, top-left.
  ImGui::SetCursorScreenPos(ImVec2(p0.x + 6, p0.y + 4));
  // The combo's items in ColorMode order (kConfidence = 4 follows kCount = 2).
  const ColorMode modes[] = {ColorMode::kHeight, ColorMode::kNormal, ColorMode::kCount,
                             ColorMode::kConfidence};
  int color = 0;
  for (int i = 0; i < 4; ++i)
    if (modes[i] == app.style.color) color = i;
  ImGui::SetNextItemWidth(90);
  if (ImGui::Combo("##color", &color, "height\0normal\0count\0confidence\0")) {
    app.style.color = modes[color];
    ++app.view_version;
  }
  app.Track("Colour by");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  if (ImGui::SliderFloat("##size", &app.style.point_size, 1.0f, 8.0f, "size %.0f px")) ++app.view_version;
  app.Track("Point size");
  ImGui::SameLine();
  if (ImGui::Checkbox("Frame", &app.style.show_frame)) ++app.view_version;
  app.Track("Frame");
  ImGui::SameLine();
  if (ImGui::Checkbox("Paths", &app.style.show_trajectories)) ++app.view_version;
  app.Track("Paths");
  ImGui::SameLine();
  if (ImGui::SmallButton("Reset view")) app.orbit_fitted = false;
  app.Track("Reset view");
  char info[128];
  if (app.deterministic)
    std::snprintf(info, sizeof(info), "%zu of %zu points", app.map_view->drawn_points(), app.sim->map().NumPoints());
  else
    std::snprintf(info, sizeof(info), "%zu of %zu points, redraw %.1f ms", app.map_view->drawn_points(),
                  app.sim->map().NumPoints(), app.last_redraw_ms);
  ImGui::GetWindowDrawList()->AddText(ImVec2(p0.x + 8, p0.y + h - ImGui::GetTextLineHeight() - 4),
                                      IM_COL32(200, 200, 200, 255), info);
}

}  // namespace ceilsim::gui
