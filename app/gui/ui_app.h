#pragma once
// The ceilsim window's state and actions. Panels (ui_*.cpp, one a panel) read and change it;
// buttons, keys and scripts all act through the same methods, so a script exercises exactly
// what a user's click does. Plain variables, as Dear ImGui's examples keep UI state.
#include <imgui.h>

#include <Eigen/Core>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ceilsim/explore/explorer.h"
#include "ceilsim/sim/relocalization_loop.h"
#include "ceilsim/sim/scenario.h"
#include "ceilsim/sim/simulation.h"
#include "gui/file_access.h"
#include "gui/map_view.h"

namespace ceilsim::gui {

enum class PanelMode { kAll, kEnvironment, kRange, kMap3d };
// "all", "environment", "range", "map3d"; throws InputError naming `what`.
PanelMode ParsePanelMode(const std::string& text, const std::string& what);

// Screen rectangle of a widget, in framebuffer pixels.
struct WidgetRect {
  ImVec2 min, max;
  ImVec2 At(float fx, float fy) const { return ImVec2(min.x + fx * (max.x - min.x), min.y + fy * (max.y - min.y)); }
};

// One engine parameter as the Parameters panel shows it (and `set NAME VALUE` in scripts).
struct ParamDef {
  enum class Kind { kFloat, kInt, kBool, kChoice };
  enum class Group { kCamera, kNoise, kOdometry, kMap, kLocalization, kMotion, kSensor };
  const char* name;   // script name, e.g. "camera.hfov"
  const char* label;  // shown in the panel
  const char* unit;   // shown after the value ("m", "deg", "")
  Kind kind;
  Group group;
  double min, max;    // range of the slider (in the shown unit)
  std::function<double(const Scenario&)> get;  // in the shown unit
  std::function<void(Scenario&, double)> set;
  std::vector<const char*> choices;  // kChoice: value = index
  bool log_scale = false;
};
const std::vector<ParamDef>& Parameters();
const ParamDef* FindParameter(const std::string& name);

// The environment panel's view: world point (x, y) -> screen pixel.
struct PlanView {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // world point at the canvas centre
  double pixels_per_metre = 0.0;                     // 0: fit the world on the next frame
  ImVec2 canvas_min = ImVec2(0, 0), canvas_size = ImVec2(1, 1);
  ImVec2 ToScreen(double x, double y) const {
    return ImVec2(float(canvas_min.x + canvas_size.x / 2 + (x - center.x()) * pixels_per_metre),
                  float(canvas_min.y + canvas_size.y / 2 - (y - center.y()) * pixels_per_metre));
  }
  Eigen::Vector2d ToWorld(ImVec2 p) const {
    return {center.x() + (p.x - canvas_min.x - canvas_size.x / 2) / pixels_per_metre,
            center.y() - (p.y - canvas_min.y - canvas_size.y / 2) / pixels_per_metre};
  }
};

class UiApp {
 public:
  // Throws InputError when the scenario's world cannot be loaded.
  explicit UiApp(const Scenario& scenario);
  ~UiApp();

  // Builds this frame's windows (between ImGui::NewFrame and ImGui::Render): keys, one queued
  // motion, play mode, then the panels of the current panel mode.
  void Draw();
  PanelMode panel_mode = PanelMode::kAll;
  // Snapshots: wall-clock figures (timings, memory) are shown as "-" so the PNG depends only on
  // the inputs.
  bool deterministic = false;

  // --- Actions (buttons, keys and scripts). Errors become `status` messages, never throws. ---
  void QueueMotion(Motion::Kind kind, double value);  // split into steps, run one a frame
  void QueueGoal(double x, double y);                 // turn towards it, drive there (estimate)
  void Measure();
  void StepTour();
  void ResetMap();
  void ResetRobot();
  // Files are named as `files` allows (any path on the desktop, names in a served UI).
  bool LoadWorld(const std::string& given);  // false (old world kept) and a message on failure
  bool LoadScenarioFile(const std::string& given);
  bool SaveScenarioFile(const std::string& given);
  bool Kidnap(double x, double y, double yaw);
  void InjectOdometryError(double dx, double dy, double dyaw);
  // Sets a parameter (shown unit) and applies it as the panel would; false if unknown/invalid.
  bool SetParameter(const std::string& name, double value);
  void ApplyParameter(const ParamDef& p);  // pushes `edit` into the simulation
  bool Busy() const {
    return !motions.empty() || explore_queue > 0 || (reloc_loop && reloc_loop->searching());
  }
  // Being lost (docs/relocalization.md): each frame is judged; while lost, one recovery frame
  // (turn in place, relocalize against the map) per tick before anything else moves.
  void TellLost();            // tells the robot it is lost and measures: the search starts
  void StepRelocalization();  // one recovery frame
  // Exploration (Controls > Explore, docs/navigation.md): one explorer step per play tick.
  void SetExploring(bool on);     // on: resumes the explorer, or starts one on the current state
  void StepExplorer();            // one step; exploring ends when the explorer has finished
  void QueueExploreSteps(int n);  // scripts: n explorer steps, one a frame
  void DropExplorer();            // its grid no longer applies (reset, another world)

  // --- Widget registry: where each named widget was drawn last frame (for scripts). ---
  void Track(const std::string& name);  // records ImGui's last item under `name`
  std::optional<WidgetRect> FindWidget(const std::string& name) const;

  // --- State. ---
  std::unique_ptr<Simulation> sim;
  Scenario edit;  // the parameters as edited (what Save writes)
  std::deque<Motion> motions;
  bool playing = false, continuous = false;
  double play_accumulator = 0.0;
  std::string status;  // last message shown under the controls
  bool status_is_error = false;
  FileAccess files;  // which files the user may name (file_access.h)
  std::string world_path, scenario_path = "scenario.yaml";
  char world_field[512] = {}, scenario_field[512] = {};  // text fields' buffers
  std::string world_field_source;                         // world_path the field last showed
  double inject[3] = {0.2, 0.0, 5.0};  // m, m, deg
  enum class ClickMode { kGoal, kKidnap } click_mode = ClickMode::kGoal;
  std::optional<Eigen::Vector2d> goal;

  // Exploration: the explorer, and its grid, frontiers and plan drawn in the environment panel.
  std::unique_ptr<Explorer> explorer;
  bool exploring = false, show_grid = true;
  int explore_queue = 0;
  size_t explorer_frames = 0;  // sim frames when the explorer last stepped (others moved: resync)
  // The explorer's lost episodes (its own detection, docs/navigation.md "Lost while exploring")
  // and how many of them resumed unrelocalized, as the status line last told them.
  size_t explorer_lost_told = 0;
  int explorer_resumed_told = 0;
  unsigned grid_texture = 0;
  int explore_version = 0, grid_texture_version = -1;

  // Relocalization: the loop, and its hypotheses drawn in the environment panel.
  std::unique_ptr<RelocalizationLoop> reloc_loop;
  bool relocalize = true, show_hypotheses = true;

  // Environment panel.
  PlanView plan;
  bool show_cells = false, show_fov = true, plan_dragged = false;
  // Environment panel: keep the true pose at the canvas centre (a building's plan fitted to
  // the canvas is a few pixels a metre); dragging the view turns it off.
  bool follow_robot = false;
  unsigned world_texture = 0;
  int world_texture_version = -1;
  int world_version = 0;

  // Range panel.
  bool show_depth = false, color_map = false, fixed_scale = false;
  bool show_landmarks = true;  // red circles on the range image
  std::optional<ImageF> preview;  // re-rendered while a camera slider moves
  CameraIntrinsics preview_intrinsics;
  unsigned range_texture = 0;
  int range_texture_version = -1;
  int range_version = 0;
  float range_lo = 0.0f, range_hi = 1.0f;  // metres the gray ramp spans

  // 3D view.
  std::unique_ptr<MapView> map_view;
  OrbitCamera orbit;
  MapViewStyle style;
  bool orbit_fitted = false, uploaded_normals = false, uploaded_confidence = false;
  int map_version = 0, map_uploaded_version = -1, view_version = 0, view_drawn_version = -1;
  int drawn_width = 0, drawn_height = 0;
  double last_redraw_ms = 0.0;
  size_t max_display_points = 150000;
  std::vector<std::pair<int, int>> map_cells;  // (ix, iy) of map cells seen from above
  int cells_version = -1;

  // Statistics.
  std::vector<float> drift_history, total_ms_history, fps_history;
  std::optional<Simulation::MapScore> score;
  int score_version = -1;
  double ui_frame_ms = 0.0;

  std::map<std::string, WidgetRect> widgets, widgets_next;

 private:
  void HandleKeys();
  void RunQueued();
  void AfterSimChange();
  void Layout();
};

// Panels.
void DrawExploreControls(UiApp& app);                        // in the Controls panel
void DrawExploreOverlay(UiApp& app, ImDrawList* draw_list);  // in the environment panel
// The status line's news of the explorer's own lost episodes since *lost_told / *resumed_told
// (updated): "Exploring: lost at step N (cause): relocalizing", or that an episode ended
// unrelocalized and exploration goes on from the estimate; empty when there is none.
std::string ExplorerLostStatus(const Explorer& ex, size_t* lost_told, int* resumed_told);
// The relocalization search's particles and hypotheses, in the environment panel.
void DrawRelocalizationOverlay(UiApp& app, ImDrawList* draw_list);
void DrawControlsPanel(UiApp& app);
void DrawParametersPanel(UiApp& app);
void DrawEnvironmentPanel(UiApp& app);
void DrawRangePanel(UiApp& app);
void DrawMap3dPanel(UiApp& app);
void DrawStatisticsPanel(UiApp& app);

// Colours shared by panels and tests.
constexpr ImU32 kTrueColor = IM_COL32(60, 220, 90, 255);
constexpr ImU32 kEstimateColor = IM_COL32(255, 150, 40, 255);
constexpr ImU32 kGoalColor = IM_COL32(80, 160, 255, 255);
// The explorer's grid over the world (alpha blended), its frontiers and its plan.
constexpr ImU32 kGridFreeColor = IM_COL32(255, 240, 120, 80);
constexpr ImU32 kGridOccupiedColor = IM_COL32(230, 40, 230, 255);
constexpr ImU32 kFrontierColor = IM_COL32(40, 110, 255, 255);
constexpr ImU32 kPlanColor = IM_COL32(255, 40, 40, 255);
// The relocalization search: particles, and its refined hypotheses (the best filled).
constexpr ImU32 kParticleColor = IM_COL32(0, 230, 230, 160);
constexpr ImU32 kHypothesisColor = IM_COL32(0, 255, 255, 255);

// Re-uploads an RGBA8 image into `*texture` (created on first use).
void UploadTexture(unsigned* texture, int width, int height, const std::vector<uint8_t>& rgba);
inline ImTextureID TextureId(unsigned t) { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(t)); }

}  // namespace ceilsim::gui
