// Controls panel: drive, measure, play the tour, reset, load a world, inject an odometry error.
// Keys (when no text field has focus): W/S drive, A/D turn, Q/E sensor pitch, Space measure,
// P play/pause.
#include <cstdio>

#include "ceilsim/core/pose.h"
#include "gui/ui_app.h"

namespace ceilsim::gui {

namespace {
bool TrackedButton(UiApp& app, const char* label, ImVec2 size = ImVec2(0, 0)) {
  const bool pressed = ImGui::Button(label, size);
  app.Track(label);
  return pressed;
}
}  // namespace

void DrawControlsPanel(UiApp& app) {
  const float w = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3;
  const double step = app.edit.max_step_distance, turn = app.edit.max_step_turn;
  ImGui::Dummy(ImVec2(w, 0));
  ImGui::SameLine();
  if (TrackedButton(app, "Forward", ImVec2(w, 0))) app.QueueMotion(Motion::Kind::kDrive, step);
  ImGui::SameLine();
  if (TrackedButton(app, "Pitch up", ImVec2(w, 0)))
    app.QueueMotion(Motion::Kind::kPitch, app.sim->robot().SensorPitch() + Deg2Rad(5));
  if (TrackedButton(app, "Left", ImVec2(w, 0))) app.QueueMotion(Motion::Kind::kTurn, turn);
  ImGui::SameLine();
  if (TrackedButton(app, "Back", ImVec2(w, 0))) app.QueueMotion(Motion::Kind::kDrive, -step);
  ImGui::SameLine();
  if (TrackedButton(app, "Right", ImVec2(w, 0))) app.QueueMotion(Motion::Kind::kTurn, -turn);
  if (TrackedButton(app, "Pitch down", ImVec2(w, 0)))
    app.QueueMotion(Motion::Kind::kPitch, app.sim->robot().SensorPitch() - Deg2Rad(5));
  ImGui::SameLine();
  if (TrackedButton(app, "Measure", ImVec2(w, 0))) app.Measure();
  ImGui::SameLine();
  ImGui::Checkbox("Continuous", &app.continuous);
  app.Track("Continuous");

  ImGui::Separator();
  ImGui::Text("Tour %zu / %zu", app.sim->ScriptPosition(), app.sim->ScriptLength());
  ImGui::SameLine();
  if (TrackedButton(app, app.playing ? "Pause" : "Play")) app.playing = !app.playing;
  app.Track("Play/Pause");
  ImGui::SameLine();
  if (TrackedButton(app, "Step")) app.StepTour();
  DrawExploreControls(app);
  if (TrackedButton(app, "Reset map")) app.ResetMap();
  ImGui::SameLine();
  if (TrackedButton(app, "Reset robot")) app.ResetRobot();
  ImGui::SameLine();
  ImGui::TextUnformatted("Click:");
  ImGui::SameLine();
  int mode = int(app.click_mode);
  ImGui::RadioButton("goal", &mode, 0);
  app.Track("Click goal");
  ImGui::SameLine();
  ImGui::RadioButton("kidnap", &mode, 1);
  app.Track("Click kidnap");
  app.click_mode = UiApp::ClickMode(mode);
  if (TrackedButton(app, "Tell lost")) app.TellLost();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Tell the robot it is lost: it turns in place and relocalizes");
  ImGui::SameLine();
  ImGui::Checkbox("Relocalize", &app.relocalize);
  app.Track("Relocalize");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Detect being lost (the scan contradicts the map) and relocalize");

  ImGui::Separator();
  if (app.world_field_source != app.world_path) {  // follows loads done elsewhere
    std::snprintf(app.world_field, sizeof(app.world_field), "%s", app.world_path.c_str());
    app.world_field_source = app.world_path;
  }
  ImGui::SetNextItemWidth(-90);
  if (ImGui::InputText("##world", app.world_field, sizeof(app.world_field)))
    app.world_path = app.world_field_source = app.world_field;
  app.Track("World file");
  if (app.files.names_only && ImGui::IsItemHovered()) {
    std::string names;
    for (const std::string& n : app.files.WorldNames()) names += (names.empty() ? "" : ", ") + n;
    ImGui::SetTooltip("A world name (this server offers: %s)", names.c_str());
  }
  ImGui::SameLine();
  if (TrackedButton(app, "Load world")) app.LoadWorld(app.world_path);

  ImGui::SetNextItemWidth(-110);
  ImGui::InputScalarN("##inject", ImGuiDataType_Double, app.inject, 3, nullptr, nullptr, "%.2f");
  app.Track("Error dx dy dyaw");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("dx [m], dy [m], dyaw [deg] added to the estimate");
  ImGui::SameLine();
  if (TrackedButton(app, "Inject error"))
    app.InjectOdometryError(app.inject[0], app.inject[1], Deg2Rad(app.inject[2]));

  ImGui::Separator();
  const PlanarPose& t = app.sim->true_pose();
  const PlanarPose& e = app.sim->robot().Estimate();
  ImGui::TextColored(ImColor(kTrueColor), "true     %7.3f %7.3f m %7.1f deg", t.x, t.y, Rad2Deg(t.yaw));
  ImGui::TextColored(ImColor(kEstimateColor), "estimate %7.3f %7.3f m %7.1f deg", e.x, e.y, Rad2Deg(e.yaw));
  ImGui::Text("sensor %.2f m, pitch %.1f deg, bumps %d", app.sim->robot().SensorHeight(),
              Rad2Deg(app.sim->robot().SensorPitch()), app.sim->bumps());
  if (!app.status.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, app.status_is_error ? ImVec4(1, 0.35f, 0.3f, 1) : ImVec4(0.7f, 0.9f, 0.7f, 1));
    ImGui::TextWrapped("%s", app.status.c_str());
    ImGui::PopStyleColor();
    app.Track("Status");
  }
}

}  // namespace ceilsim::gui
