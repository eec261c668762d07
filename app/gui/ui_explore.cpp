// Exploration in the window (docs/navigation.md, docs/gui.md): the Explore toggle in the
// Controls panel runs the frontier explorer one motion per play tick; the environment panel
// draws its occupancy grid (free cells tinted, occupied cells magenta, unknown cells left as the
// world shows them), its frontiers (blue) and its current plan (red line, goal ring).
#include <algorithm>
#include <cmath>
#include <exception>

#include "gui/ui_app.h"

namespace ceilsim::gui {

namespace {

// Creates the explorer on the current state when there is none. False (and a red status) when
// it cannot start.
bool EnsureExplorer(UiApp& app) {
  if (app.explorer) return true;
  try {
    // With the window's relocalization loop, which the explorer then judges its frames with
    // (the window runs the recovery frames itself, before anything else moves).
    ExploreOptions o;
    o.relocalize = app.relocalize && app.reloc_loop != nullptr;
    app.explorer = std::make_unique<Explorer>(*app.sim, o, app.reloc_loop.get());  // measures once
  } catch (const std::exception& e) {
    app.status = std::string("Explore: ") + e.what();
    app.status_is_error = true;
    return false;
  }
  app.explorer_frames = app.sim->frames().size();
  ++app.explore_version;
  return true;
}

void Put(std::vector<uint8_t>& rgba, size_t i, ImU32 c) {
  rgba[4 * i + 0] = uint8_t(c >> IM_COL32_R_SHIFT);
  rgba[4 * i + 1] = uint8_t(c >> IM_COL32_G_SHIFT);
  rgba[4 * i + 2] = uint8_t(c >> IM_COL32_B_SHIFT);
  rgba[4 * i + 3] = uint8_t(c >> IM_COL32_A_SHIFT);
}

}  // namespace

std::string ExplorerLostStatus(const Explorer& ex, size_t* lost_told, int* resumed_told) {
  const std::vector<ExploreLostEpisode>& eps = ex.lost_episodes();
  int resumed = 0;
  for (const ExploreLostEpisode& e : eps) resumed += e.resumed ? 1 : 0;
  std::string text;
  if (eps.size() > *lost_told) {
    const ExploreLostEpisode& e = eps.back();
    text = "Exploring: lost at step " + std::to_string(e.step) + " (" + e.cause + "): relocalizing";
  } else if (resumed > *resumed_told) {
    const ExploreLostEpisode& e = eps.back();
    text = "Exploring: not relocalized after " + std::to_string(e.frames) +
           " frames; exploring on from the estimate (" + std::to_string(resumed) + " of " +
           std::to_string(ex.options().max_unrelocalized - 1) + " allowed)";
  }
  *lost_told = eps.size();
  *resumed_told = resumed;
  return text;
}

void UiApp::DropExplorer() {
  explorer.reset();
  explorer_lost_told = 0;
  explorer_resumed_told = 0;
  exploring = false;
  explore_queue = 0;
  ++explore_version;
}

void UiApp::SetExploring(bool on) {
  if (!on) {
    exploring = false;
    status = "Exploration paused";
    status_is_error = false;
    return;
  }
  if (!EnsureExplorer(*this)) return;
  if (explorer->finished() && explorer->stop_reason() != "no reachable frontier") {
    status = "Exploration finished: " + explorer->stop_reason();
    status_is_error = false;
    return;
  }
  exploring = true;
  playing = false;  // the tour and the explorer would both move the robot
  status = "Exploring";
  status_is_error = false;
}

void UiApp::QueueExploreSteps(int n) {
  if (n > 0 && EnsureExplorer(*this)) explore_queue += n;
}

void UiApp::StepExplorer() {
  if (!EnsureExplorer(*this)) {
    exploring = false;
    explore_queue = 0;
    return;
  }
  if (sim->frames().size() != explorer_frames) explorer->Resync();  // the user moved or measured
  bool moved = false;
  try {
    moved = explorer->Step();
  } catch (const std::exception& e) {
    status = std::string("Explore: ") + e.what();
    status_is_error = true;
    exploring = false;
    explore_queue = 0;
    return;
  }
  explorer_frames = sim->frames().size();
  ++explore_version;
  // What the explorer itself found: lost (its frame judged by the window's loop, which then
  // searches before anything else moves) or resumed without being relocalized.
  const std::string lost =
      ExplorerLostStatus(*explorer, &explorer_lost_told, &explorer_resumed_told);
  if (!lost.empty()) {
    status = lost;
    status_is_error = false;
  }
  if (moved) {
    AfterSimChange();
    return;
  }
  exploring = false;
  explore_queue = 0;
  status = "Exploration finished: " + explorer->stop_reason() + " after " +
           std::to_string(explorer->steps()) + " steps";
  status_is_error = false;
}

void DrawExploreControls(UiApp& app) {
  bool on = app.exploring;
  if (ImGui::Checkbox("Explore", &on)) app.SetExploring(on);
  app.Track("Explore");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Frontier exploration from the robot's own data, one motion per play tick");
  if (!app.explorer) return;
  ImGui::SameLine();
  const Explorer& ex = *app.explorer;
  ImGui::Text("%d steps, %zu frontiers, %d re-plans%s", ex.steps(), ex.frontiers().size(),
              ex.replans(), ex.finished() ? ", done" : "");
  if (!ex.lost_episodes().empty()) {
    int found = 0;
    for (const ExploreLostEpisode& e : ex.lost_episodes()) found += e.found ? 1 : 0;
    ImGui::SameLine();
    ImGui::Text("; lost %zu times (%d relocalized)%s", ex.lost_episodes().size(), found,
                ex.relocalizing() ? ", relocalizing" : "");
  }
}

void DrawExploreOverlay(UiApp& app, ImDrawList* dl) {
  if (!app.explorer || !app.show_grid) return;
  const Explorer& ex = *app.explorer;
  const OccupancyGrid& g = ex.grid();
  const GridCell lo = g.touched_lo(), hi = g.touched_hi();
  if (lo.x > hi.x) return;
  const int w = hi.x - lo.x + 1, h = hi.y - lo.y + 1;
  if (app.grid_texture_version != app.explore_version) {
    // Row 0 = the northern row (hi.y), as the world texture.
    std::vector<uint8_t> rgba(size_t(w) * h * 4, 0);
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const CellState s = g.State({x, y});
        const size_t i = size_t(hi.y - y) * w + (x - lo.x);
        if (s == CellState::kFree)
          Put(rgba, i, kGridFreeColor);
        else if (s == CellState::kOccupied)
          Put(rgba, i, kGridOccupiedColor);
      }
    for (const Frontier& f : ex.frontiers())
      for (const GridCell& c : f.cells)
        if (c.x >= lo.x && c.y >= lo.y && c.x <= hi.x && c.y <= hi.y)
          Put(rgba, size_t(hi.y - c.y) * w + (c.x - lo.x), kFrontierColor);
    UploadTexture(&app.grid_texture, w, h, rgba);
    app.grid_texture_version = app.explore_version;
  }
  const PlanView& v = app.plan;
  const double res = g.resolution();
  const Eigen::Vector2d a = g.origin() + res * Eigen::Vector2d(lo.x, lo.y);
  const Eigen::Vector2d b = g.origin() + res * Eigen::Vector2d(hi.x + 1, hi.y + 1);
  dl->AddImage(TextureId(app.grid_texture), v.ToScreen(a.x(), b.y()), v.ToScreen(b.x(), a.y()));

  const Path& plan = ex.plan();
  if (ex.has_goal() && plan.cells.size() >= 2) {
    std::vector<ImVec2> pts;
    pts.reserve(plan.cells.size());
    for (const GridCell& c : plan.cells) {
      const Eigen::Vector2d p = g.Centre(c);
      pts.push_back(v.ToScreen(p.x(), p.y()));
    }
    dl->AddPolyline(pts.data(), int(pts.size()), kPlanColor, 0, 2.5f);
  }
  if (ex.has_goal()) {
    const Eigen::Vector2d p = g.Centre(ex.goal());
    dl->AddCircle(v.ToScreen(p.x(), p.y()), 6.0f, kPlanColor, 16, 2.5f);
  }

  // Legend, top-right.
  const float lh = ImGui::GetTextLineHeight();
  const ImVec2 p0 = v.canvas_min;
  const ImVec2 lg(p0.x + v.canvas_size.x - 150, p0.y + 30);
  dl->AddRectFilled(lg, ImVec2(lg.x + 142, lg.y + 4 * lh + 8), IM_COL32(0, 0, 0, 170));
  const ImU32 swatch[4] = {kGridFreeColor | IM_COL32_A_MASK, kGridOccupiedColor, kFrontierColor,
                           kPlanColor};
  const char* label[4] = {"grid: free", "grid: occupied", "frontier", "plan"};
  for (int i = 0; i < 4; ++i) {
    const float y = lg.y + 4 + i * lh;
    dl->AddRectFilled(ImVec2(lg.x + 6, y + 2), ImVec2(lg.x + 16, y + lh - 2), swatch[i]);
    dl->AddText(ImVec2(lg.x + 22, y), IM_COL32_WHITE, label[i]);
  }
}

}  // namespace ceilsim::gui
