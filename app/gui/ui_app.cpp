#include "gui/ui_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/mapping/point_map.h"
#include "gui/gl_loader.h"
#include "gui/platform.h"

namespace ceilsim::gui {

PanelMode ParsePanelMode(const std::string& text, const std::string& what) {
  if (text == "all") return PanelMode::kAll;
  if (text == "environment") return PanelMode::kEnvironment;
  if (text == "range") return PanelMode::kRange;
  if (text == "map3d") return PanelMode::kMap3d;
  throw InputError(what + ": '" + text + "' is not one of all, environment, range, map3d");
}

void UploadTexture(unsigned* texture, int width, int height, const std::vector<uint8_t>& rgba) {
  if (*texture == 0) glGenTextures(1, texture);
  glBindTexture(GL_TEXTURE_2D, *texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glBindTexture(GL_TEXTURE_2D, 0);
}

UiApp::UiApp(const Scenario& scenario)
    : sim(std::make_unique<Simulation>(scenario)), edit(scenario), world_path(scenario.world) {
  map_view = std::make_unique<MapView>();
  RelocalizationLoopOptions lo;
  lo.relocalizer.seed = scenario.seed;
  reloc_loop = std::make_unique<RelocalizationLoop>(lo);
  Measure();  // the window opens with a range image and the first frame in the map
  status = "Ready: " + std::string(sim->world().source);
}

UiApp::~UiApp() {
  if (world_texture) glDeleteTextures(1, &world_texture);
  if (range_texture) glDeleteTextures(1, &range_texture);
  if (grid_texture) glDeleteTextures(1, &grid_texture);
}

void UiApp::Track(const std::string& name) {
  widgets_next[name] = WidgetRect{ImGui::GetItemRectMin(), ImGui::GetItemRectMax()};
}

std::optional<WidgetRect> UiApp::FindWidget(const std::string& name) const {
  auto it = widgets.find(name);
  if (it == widgets.end()) return std::nullopt;
  return it->second;
}

void UiApp::AfterSimChange() {
  ++range_version;
  ++map_version;
  preview.reset();
  const PlanarPose& t = sim->true_pose();
  const PlanarPose& e = sim->robot().Estimate();
  drift_history.push_back(float(std::hypot(t.x - e.x, t.y - e.y)));
  if (!sim->frames().empty()) total_ms_history.push_back(float(sim->frames().back().timings.total));
  const size_t keep = 600;
  if (drift_history.size() > keep) drift_history.erase(drift_history.begin());
  if (total_ms_history.size() > keep) total_ms_history.erase(total_ms_history.begin());
  if (relocalize && reloc_loop && !reloc_loop->searching() &&
      reloc_loop->state() != LoopState::kGaveUp) {
    const size_t events = reloc_loop->events().size();
    if (reloc_loop->Observe(*sim) == LoopState::kLost || reloc_loop->events().size() > events) {
      status = "Lost (" + reloc_loop->events().back().cause + "): relocalizing";
      status_is_error = false;
    }
  }
}

void UiApp::TellLost() {
  if (reloc_loop->state() == LoopState::kGaveUp) reloc_loop->Reset();
  sim->TellLost();
  Measure();
}

void UiApp::StepRelocalization() {
  if (!reloc_loop || !reloc_loop->searching()) return;
  try {
    reloc_loop->Recover(*sim);
  } catch (const std::exception& e) {
    status = std::string("Relocalization failed: ") + e.what();
    status_is_error = true;
    reloc_loop->Reset();
    return;
  }
  AfterSimChange();
  const RelocalizationEvent& e = reloc_loop->events().back();
  char text[256];
  if (reloc_loop->searching()) {
    std::snprintf(text, sizeof text, "Lost: relocalizing, frame %d, %zu hypotheses (%s)", e.frames,
                  reloc_loop->tracked().size(), reloc_loop->last_step().message.c_str());
    status_is_error = false;
  } else if (e.found) {
    std::snprintf(text, sizeof text, "Relocalized at %.2f %.2f m %.1f deg after %d frames",
                  e.pose.x, e.pose.y, Rad2Deg(e.pose.yaw), e.frames);
    status_is_error = false;
  } else {
    std::snprintf(text, sizeof text, "Relocalization gave up after %d frames: %s", e.frames,
                  e.cause.c_str());
    status_is_error = true;
  }
  status = text;
}

void UiApp::QueueMotion(Motion::Kind kind, double value) {
  Motion m;
  m.kind = kind;
  m.value = value;
  for (const Motion& part : SplitMotions({m}, edit.max_step_distance, edit.max_step_turn))
    motions.push_back(part);
}

void UiApp::QueueGoal(double x, double y) {
  const PlanarPose& e = sim->robot().Estimate();
  const double turn = WrapAngle(std::atan2(y - e.y, x - e.x) - e.yaw);
  const double distance = std::hypot(x - e.x, y - e.y);
  goal = Eigen::Vector2d(x, y);
  if (std::abs(turn) > 1e-9) QueueMotion(Motion::Kind::kTurn, turn);
  if (distance > 1e-9) QueueMotion(Motion::Kind::kDrive, distance);
  status = "Goal set";
  status_is_error = false;
}

void UiApp::Measure() {
  try {
    sim->Measure();
  } catch (const std::exception& e) {
    status = std::string("Measure failed: ") + e.what();
    status_is_error = true;
  }
  AfterSimChange();
}

void UiApp::StepTour() {
  if (sim->ScriptDone()) {
    playing = false;
    status = "Tour finished";
    status_is_error = false;
    return;
  }
  sim->StepScript();
  AfterSimChange();
}

void UiApp::ResetMap() {
  DropExplorer();
  sim->ResetMap();
  reloc_loop->Reset();  // a search holds the old map
  score.reset();
  ++map_version;
  status = "Map cleared";
  status_is_error = false;
}

void UiApp::ResetRobot() {
  DropExplorer();
  sim->ResetRobot();
  sim->ClearLost();
  reloc_loop->Reset();
  motions.clear();
  goal.reset();
  drift_history.clear();
  AfterSimChange();
  status = "Robot reset to the start";
  status_is_error = false;
}

bool UiApp::LoadWorld(const std::string& given) {
  std::string path;
  try {
    path = files.World(given);
    sim->LoadWorld(path);
  } catch (const std::exception& e) {
    status = e.what();
    status_is_error = true;
    return false;
  }
  DropExplorer();
  reloc_loop->Reset();
  ++world_version;
  plan.pixels_per_metre = 0;
  orbit_fitted = false;
  edit.world = path;
  world_path = given;
  AfterSimChange();
  status = "Loaded world " + given;
  status_is_error = false;
  for (const std::string& w : sim->world().warnings) status += "\nwarning: " + w;
  return true;
}

bool UiApp::LoadScenarioFile(const std::string& given) {
  try {
    Scenario s = LoadScenario(files.Scenario(given, false));
    auto next = std::make_unique<Simulation>(s);
    DropExplorer();  // it holds the old simulation
    sim = std::move(next);
    edit = s;
    RelocalizationLoopOptions lo;
    lo.relocalizer.seed = s.seed;
    reloc_loop = std::make_unique<RelocalizationLoop>(lo);
  } catch (const std::exception& e) {
    status = e.what();
    status_is_error = true;
    return false;
  }
  motions.clear();
  playing = false;
  goal.reset();
  drift_history.clear();
  total_ms_history.clear();
  score.reset();
  ++world_version;
  plan.pixels_per_metre = 0;
  orbit_fitted = false;
  world_path = edit.world;
  AfterSimChange();
  status = "Loaded scenario " + given;
  status_is_error = false;
  return true;
}

bool UiApp::SaveScenarioFile(const std::string& given) {
  try {
    const std::string path = files.Scenario(given, true);
    edit.start = sim->scenario().start;
    SaveScenario(edit, path);
  } catch (const std::exception& e) {
    status = e.what();
    status_is_error = true;
    return false;
  }
  status = "Saved " + given;
  status_is_error = false;
  return true;
}

bool UiApp::Kidnap(double x, double y, double yaw) {
  try {
    sim->Kidnap(PlanarPose{x, y, yaw});
  } catch (const std::exception& e) {
    status = e.what();
    status_is_error = true;
    return false;
  }
  motions.clear();
  AfterSimChange();
  status = "Robot moved (the estimate was not told)";
  status_is_error = false;
  return true;
}

void UiApp::InjectOdometryError(double dx, double dy, double dyaw) {
  sim->InjectOdometryError(dx, dy, dyaw);
  AfterSimChange();
  status = "Odometry error injected";
  status_is_error = false;
}

bool UiApp::SetParameter(const std::string& name, double value) {
  const ParamDef* p = FindParameter(name);
  if (p == nullptr) {
    status = "no parameter '" + name + "'";
    status_is_error = true;
    return false;
  }
  if (value < p->min || value > p->max) {
    status = name + ": " + std::to_string(value) + " is outside [" + std::to_string(p->min) + ", " +
             std::to_string(p->max) + "]";
    status_is_error = true;
    return false;
  }
  p->set(edit, value);
  ApplyParameter(*p);
  return !status_is_error;
}

void UiApp::ApplyParameter(const ParamDef& p) {
  using G = ParamDef::Group;
  try {
    switch (p.group) {
      case G::kCamera:
      case G::kNoise:
        edit.camera.Validate("camera");
        sim->SetCamera(edit.camera);
        break;
      case G::kOdometry:
        edit.odometry.Validate("odometry");
        sim->SetOdometryNoise(edit.odometry);
        break;
      case G::kMap:
        sim->SetMapSettings(edit.map);
        ++map_version;
        score.reset();
        break;
      case G::kLocalization:
        sim->SetLocalization(edit.localization);
        break;
      case G::kSensor:
        sim->SetSensorHeight(edit.sensor_height);
        sim->SetSensorPitch(edit.sensor_pitch);
        break;
      case G::kMotion:
        break;
    }
  } catch (const std::exception& e) {
    status = e.what();
    status_is_error = true;
    return;
  }
  status_is_error = false;
  status = std::string(p.label) + " set";
  if (p.group == G::kCamera || p.group == G::kNoise || p.group == G::kSensor) {
    // Re-render the range image at once with the true pose (nothing goes into the map).
    try {
      preview = RenderRange(sim->world(), sim->TrueCameraPose(), edit.camera, sim->frames().size());
      preview_intrinsics = edit.camera.intrinsics;
      ++range_version;
    } catch (const std::exception& e) {
      status = e.what();
      status_is_error = true;
    }
  }
}

void UiApp::HandleKeys() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  const auto pressed = [](int k) { return ImGui::IsKeyPressed(k, true); };
  if (pressed('W')) QueueMotion(Motion::Kind::kDrive, edit.max_step_distance);
  if (pressed('S')) QueueMotion(Motion::Kind::kDrive, -edit.max_step_distance);
  if (pressed('A')) QueueMotion(Motion::Kind::kTurn, edit.max_step_turn);
  if (pressed('D')) QueueMotion(Motion::Kind::kTurn, -edit.max_step_turn);
  if (pressed('Q')) QueueMotion(Motion::Kind::kPitch, sim->robot().SensorPitch() + Deg2Rad(5));
  if (pressed('E')) QueueMotion(Motion::Kind::kPitch, sim->robot().SensorPitch() - Deg2Rad(5));
  if (ImGui::IsKeyPressed(key::kSpace, false)) Measure();
  if (ImGui::IsKeyPressed('P', false)) playing = !playing;
}

void UiApp::RunQueued() {
  if (reloc_loop && reloc_loop->searching()) {  // a lost robot first finds itself
    StepRelocalization();
    return;
  }
  if (!motions.empty()) {
    const Motion m = motions.front();
    motions.pop_front();
    try {
      if (m.kind == Motion::Kind::kPitch) {
        edit.sensor_pitch = m.value;
      } else if (m.kind == Motion::Kind::kHeight) {
        edit.sensor_height = m.value;
      }
      sim->Step(m);
    } catch (const std::exception& e) {
      status = e.what();
      status_is_error = true;
      motions.clear();
    }
    AfterSimChange();
    if (motions.empty()) goal.reset();
    return;
  }
  if (explore_queue > 0) {
    --explore_queue;
    StepExplorer();
    return;
  }
  const double dt = ImGui::GetIO().DeltaTime;
  if (playing || continuous || exploring) {
    play_accumulator += dt * edit.steps_per_second;
    if (play_accumulator >= 1.0) {
      play_accumulator = std::min(play_accumulator - 1.0, 1.0);  // at most one step a frame
      if (exploring) StepExplorer();
      else if (playing) StepTour();
      else Measure();
    }
  } else {
    play_accumulator = 0.0;
  }
}

void UiApp::Layout() {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;
  const auto place = [&](float x, float y, float w, float h) {
    ImGui::SetNextWindowPos(ImVec2(std::floor(x), std::floor(y)), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(std::floor(w), std::floor(h)), ImGuiCond_Always);
  };
  if (panel_mode != PanelMode::kAll) {
    place(0, 0, d.x, d.y);
    const ImGuiWindowFlags flags = fixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar;
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
    const char* name = panel_mode == PanelMode::kEnvironment ? "Environment"
                       : panel_mode == PanelMode::kRange     ? "Range image"
                                                             : "3D map";
    ImGui::Begin(name, nullptr, flags);
    ImGui::PopStyleVar(2);
    if (panel_mode == PanelMode::kEnvironment) DrawEnvironmentPanel(*this);
    else if (panel_mode == PanelMode::kRange) DrawRangePanel(*this);
    else DrawMap3dPanel(*this);
    ImGui::End();
    return;
  }
  const float left = std::clamp(d.x * 0.25f, 260.0f, 420.0f);
  const float controls_h = std::min(d.y * 0.46f, 400.0f);
  const float rw = (d.x - left) / 2, rh = d.y / 2;
  place(0, 0, left, controls_h);
  ImGui::Begin("Controls", nullptr, fixed);
  DrawControlsPanel(*this);
  ImGui::End();
  place(0, controls_h, left, d.y - controls_h);
  ImGui::Begin("Parameters", nullptr, fixed);
  DrawParametersPanel(*this);
  ImGui::End();
  place(left, 0, rw, rh);
  ImGui::Begin("Environment", nullptr, fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  DrawEnvironmentPanel(*this);
  ImGui::End();
  place(left + rw, 0, d.x - left - rw, rh);
  ImGui::Begin("3D map", nullptr, fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  DrawMap3dPanel(*this);
  ImGui::End();
  place(left, rh, rw, d.y - rh);
  ImGui::Begin("Range image", nullptr, fixed | ImGuiWindowFlags_NoScrollbar);
  DrawRangePanel(*this);
  ImGui::End();
  place(left + rw, rh, d.x - left - rw, d.y - rh);
  ImGui::Begin("Statistics", nullptr, fixed);
  DrawStatisticsPanel(*this);
  ImGui::End();
}

void UiApp::Draw() {
  widgets_next.clear();
  HandleKeys();
  RunQueued();
  Layout();
  widgets.swap(widgets_next);
}

}  // namespace ceilsim::gui
