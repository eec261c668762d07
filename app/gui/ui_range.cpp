// Range image panel: the latest measurement (or, while a camera parameter changes, a fresh
// rendering from the true pose) in gray (near = light, no data = black) or a colour map, with
// a colour bar in metres. Hover shows pixel, range, depth and the 3D point.
#include <algorithm>
#include <cmath>

#include "ceilsim/core/intrinsics.h"
#include "gui/ui_app.h"

namespace ceilsim::gui {

namespace {

// Blue - cyan - green - yellow - red, t in [0, 1] (the same ramp as shaders/points.vert).
ImVec4 Ramp(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  const auto c = [](float x) { return std::clamp(x, 0.0f, 1.0f); };
  return ImVec4(c(1.5f - std::abs(4 * t - 3)), c(1.5f - std::abs(4 * t - 2)), c(1.5f - std::abs(4 * t - 1)), 1);
}

// Gray level of a value in [lo, hi]: 255 at lo (near) down to 40 at hi; 0 = no data.
uint8_t Gray(float v, float lo, float hi) {
  const float t = std::clamp((v - lo) / std::max(1e-6f, hi - lo), 0.0f, 1.0f);
  return uint8_t(std::lround(255.0f - 215.0f * t));
}

}  // namespace

void DrawRangePanel(UiApp& app) {
  const bool use_preview = app.preview.has_value();
  const ImageF& range = use_preview ? *app.preview : app.sim->last_measurement().range;
  const CameraIntrinsics& K = use_preview ? app.preview_intrinsics : app.sim->last_measurement().intrinsics;

  ImGui::SetCursorPos(ImVec2(ImGui::GetCursorPosX() + 4, ImGui::GetCursorPosY() + 2));
  int mode = app.show_depth ? 1 : 0;
  if (ImGui::RadioButton("RANGE", &mode, 0)) ++app.range_version;
  app.Track("RANGE");
  ImGui::SameLine();
  if (ImGui::RadioButton("DEPTH", &mode, 1)) ++app.range_version;
  app.Track("DEPTH");
  app.show_depth = mode == 1;
  ImGui::SameLine();
  if (ImGui::Checkbox("Colour", &app.color_map)) ++app.range_version;
  app.Track("Colour");
  ImGui::SameLine();
  if (ImGui::Checkbox("Fixed scale", &app.fixed_scale)) ++app.range_version;
  app.Track("Fixed scale");
  ImGui::SameLine();
  ImGui::Checkbox("Landmarks", &app.show_landmarks);
  app.Track("Landmarks");
  if (use_preview) {
    ImGui::SameLine();
    ImGui::TextDisabled("(preview)");
  }
  if (range.empty()) {
    ImGui::TextUnformatted("No measurement yet: press Measure (Space).");
    return;
  }
  const ImageF shown = app.show_depth ? RangeToDepth(K, range) : range;

  if (app.range_texture_version != app.range_version) {
    float lo = 1e30f, hi = 0.0f;
    for (float v : shown.data)
      if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
    if (app.fixed_scale || hi <= 0) lo = 0.0f, hi = float(K.max_range);
    if (hi <= lo) hi = lo + 0.01f;
    app.range_lo = lo;
    app.range_hi = hi;
    std::vector<uint8_t> rgba(shown.data.size() * 4);
    for (size_t i = 0; i < shown.data.size(); ++i) {
      const float v = shown.data[i];
      uint8_t* p = &rgba[i * 4];
      if (v <= 0) {
        p[0] = p[1] = p[2] = 0;
      } else if (app.color_map) {
        const ImVec4 c = Ramp((v - lo) / (hi - lo));
        p[0] = uint8_t(c.x * 255), p[1] = uint8_t(c.y * 255), p[2] = uint8_t(c.z * 255);
      } else {
        p[0] = p[1] = p[2] = Gray(v, lo, hi);
      }
      p[3] = 255;
    }
    UploadTexture(&app.range_texture, shown.width, shown.height, rgba);
    app.range_texture_version = app.range_version;
  }

  // Image fitted into the panel, leaving room for the colour bar on the right.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float bar_w = 70.0f;
  const float scale = std::max(0.01f, std::min((avail.x - bar_w) / shown.width, (avail.y - 4) / shown.height));
  const ImVec2 img_size(shown.width * scale, shown.height * scale);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::Image(TextureId(app.range_texture), img_size);
  app.Track("Range image");
  // Landmarks the robot detected (red), at their pixels: every frame in the landmark
  // localization modes, every fifth frame (when they are scored) otherwise.
  if (app.show_landmarks) {
    ImDrawList* ov = ImGui::GetWindowDrawList();
    for (const Landmark& l : app.sim->last_landmarks())
      ov->AddCircle(ImVec2(p0.x + (float(l.u) + 0.5f) * scale, p0.y + (float(l.row) + 0.5f) * scale),
                    4.0f, IM_COL32(255, 40, 40, 255), 12, 2.0f);
  }
  if (ImGui::IsItemHovered()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int u = std::clamp(int((m.x - p0.x) / scale), 0, shown.width - 1);
    const int row = std::clamp(int((m.y - p0.y) / scale), 0, shown.height - 1);
    const float r = range.at(u, row);
    if (r > 0) {
      const Eigen::Vector3d body = r * K.UnitRay(u, row);
      const Eigen::Vector3d world = app.sim->robot().EstimatedCameraPose().ToIsometry() * body;
      ImGui::SetTooltip("pixel (%d, %d)\nrange %.3f m\ndepth %.3f m\nbody (%.3f, %.3f, %.3f) m\n"
                        "world (%.3f, %.3f, %.3f) m (estimated pose)",
                        u, row, r, body.x(), body.x(), body.y(), body.z(), world.x(), world.y(), world.z());
    } else {
      ImGui::SetTooltip("pixel (%d, %d)\nno data", u, row);
    }
  }

  // Colour bar in metres, near (top) to far (bottom).
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float bx = p0.x + img_size.x + 8, by = p0.y, bh = img_size.y;
  const int steps = 64;
  for (int i = 0; i < steps; ++i) {
    const float t0 = float(i) / steps, t1 = float(i + 1) / steps;
    const float v = app.range_lo + (t0 + 0.5f / steps) * (app.range_hi - app.range_lo);
    ImU32 c;
    if (app.color_map) c = ImGui::ColorConvertFloat4ToU32(Ramp((v - app.range_lo) / (app.range_hi - app.range_lo)));
    else {
      const uint8_t g = Gray(v, app.range_lo, app.range_hi);
      c = IM_COL32(g, g, g, 255);
    }
    dl->AddRectFilled(ImVec2(bx, by + t0 * bh), ImVec2(bx + 14, by + t1 * bh + 1), c);
  }
  for (int i = 0; i <= 4; ++i) {
    const float t = i / 4.0f;
    char label[32];
    std::snprintf(label, sizeof(label), "%.2f m", app.range_lo + t * (app.range_hi - app.range_lo));
    const float y = std::min(by + t * bh, by + bh - ImGui::GetTextLineHeight());
    dl->AddText(ImVec2(bx + 18, y), IM_COL32(220, 220, 220, 255), label);
  }
}

}  // namespace ceilsim::gui
