// The window off-screen (OSMesa) on the default scenario: what the panels draw is checked
// against numbers worked out independently of the UI code (the fit rule of the environment
// panel, the pinhole projection of the orbit camera, the gray ramp of the range panel), and
// input (scripts, keys, clicks, sliders, text fields) changes the simulation as a user expects.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/mapping/point_map.h"
#include "gui/gui_context.h"
#include "gui/platform_osmesa.h"
#include "gui/ui_app.h"
#include "gui/ui_script.h"
#ifdef CEILSIM_HAS_SWEEP
#include "ceilsim/sweep/sweep_spec.h"
#endif

namespace ceilsim::gui {
namespace {

constexpr int kW = 1280, kH = 800;

class UiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    platform_ = new PlatformOsmesa(kW, kH);
    context_ = new GuiContext(*platform_, 1.0 / 30.0);
  }
  static void TearDownTestSuite() {
    delete context_;
    delete platform_;
  }
  void SetUp() override { app_ = std::make_unique<UiApp>(DefaultScenario()); }
  void TearDown() override { app_.reset(); }

  RgbaImage Frames(int n) {
    RgbaImage img;
    for (int i = 0; i < n; ++i) context_->Frame([&] { app_->Draw(); }, i == n - 1 ? &img : nullptr);
    return img;
  }
  // Runs a script to its end (plus two frames); returns the last frame.
  RgbaImage RunScript(const std::string& text) {
    Frames(1);
    ScriptRunner runner(ParseScript(text, "test"));
    for (int i = 0; i < 2000 && runner.Advance(*app_, context_->feeder()); ++i) Frames(1);
    EXPECT_TRUE(runner.done());
    return Frames(2);
  }

  static PlatformOsmesa* platform_;
  static GuiContext* context_;
  std::unique_ptr<UiApp> app_;
};
PlatformOsmesa* UiTest::platform_ = nullptr;
GuiContext* UiTest::context_ = nullptr;

bool Near(const uint8_t* p, int r, int g, int b, int tol) {
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}

TEST_F(UiTest, RangePanelShowsGrayGradientMatchingTheMeasurement) {
  app_->panel_mode = PanelMode::kRange;
  app_->show_landmarks = false;  // the red overlay would hide the gray levels it checks
  app_->Measure();
  const RgbaImage img = Frames(2);
  const auto rect = app_->FindWidget("Range image");
  ASSERT_TRUE(rect.has_value());
  const ImageF& range = app_->sim->last_measurement().range;
  const float scale = (rect->max.x - rect->min.x) / range.width;
  ASSERT_GT(scale, 1.0f);
  std::set<int> levels;
  int checked = 0, valid = 0;
  for (int row = 0; row < range.height; row += 3)
    for (int u = 0; u < range.width; u += 3) {
      const int x = int(rect->min.x + (u + 0.5f) * scale),
                y = int(rect->min.y + (row + 0.5f) * scale);
      const uint8_t* p = img.at(x, y);
      EXPECT_EQ(p[0], p[1]);
      EXPECT_EQ(p[1], p[2]);
      levels.insert(p[0]);
      const float r = range.at(u, row);
      // The ramp: 255 at the nearest range shown, 40 at the farthest, 0 where there is no data.
      int expected = 0;
      if (r > 0) {
        const float t = (r - app_->range_lo) / (app_->range_hi - app_->range_lo);
        expected = int(std::lround(255.0f - 215.0f * t));
        ++valid;
      }
      EXPECT_NEAR(p[0], expected, 1) << "pixel " << u << "," << row << " range " << r;
      ++checked;
    }
  EXPECT_GT(valid, checked / 2);
  EXPECT_GE(levels.size(), 60u) << "a wall seen at a slant should give a gradient";
}

TEST_F(UiTest, MapPointIsDrawnWhereThePinholeProjectsIt) {
  app_->panel_mode = PanelMode::kMap3d;
  app_->Measure();
  app_->style.point_size = 3.0f;
  app_->style.show_frame = false;
  app_->style.show_trajectories = false;
  const World& w = app_->sim->world();
  const Eigen::Vector2d c = w.origin + w.Extent() / 2;
  // Orbit camera, derived by hand: eye = T + d (cos p cos y, cos p sin y, sin p), looking at T,
  // +z up, vertical FOV 45 deg, focal length in pixels f = (H/2) / tan(22.5 deg).
  const Eigen::Vector3d T(c.x(), c.y(), 1.0);
  const double yaw = Deg2Rad(-60), pitch = Deg2Rad(50), d = 20.0;
  char cmd[128];
  std::snprintf(cmd, sizeof(cmd), "view3d %f %f %f %f %f %f\n", Rad2Deg(yaw), Rad2Deg(pitch), d,
                T.x(), T.y(), T.z());
  const RgbaImage img = RunScript(cmd);
  const Eigen::Vector3d eye =
      T + d * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                              std::sin(pitch));
  const Eigen::Vector3d fwd = (T - eye).normalized();
  const Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(fwd);
  const double f = (kH / 2.0) / std::tan(Deg2Rad(22.5));
  const auto project = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d v = p - eye;
    return Eigen::Vector2d(kW / 2.0 + f * v.dot(right) / v.dot(fwd),
                           kH / 2.0 - f * v.dot(up) / v.dot(fwd));
  };
  const std::vector<MapPoint> points = app_->sim->map().Points();
  ASSERT_GT(points.size(), 1000u);
  ASSERT_LE(points.size(), app_->max_display_points);  // no decimation: every point is drawn
  // The point that lands furthest right: drawn at its pixel, with background just beyond it.
  size_t best = 0;
  for (size_t i = 0; i < points.size(); ++i)
    if (project(points[i].position).x() > project(points[best].position).x()) best = i;
  const Eigen::Vector2d px = project(points[best].position);
  ASSERT_GT(px.x(), 10);
  ASSERT_LT(px.x(), kW - 10);
  ASSERT_GT(px.y(), 40);
  ASSERT_LT(px.y(), kH - 30);
  const int x = int(px.x()), y = int(px.y());
  int drawn = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (!Near(img.at(x + dx, y + dy), 15, 15, 20, 3)) ++drawn;
  EXPECT_GE(drawn, 4) << "point at " << px.transpose();
  for (int dy = -3; dy <= 3; ++dy)
    EXPECT_TRUE(Near(img.at(x + 5, y + dy), 15, 15, 20, 3))
        << "beyond the rightmost point, row " << dy;
  // And a point at the orbit target's own place would be at the image centre.
  EXPECT_NEAR(project(T).x(), kW / 2.0, 1e-9);
}

TEST_F(UiTest, RobotIsDrawnAtItsPosePixel) {
  app_->panel_mode = PanelMode::kEnvironment;
  RunScript("drive 0.5\nturn 30\n");
  const RgbaImage img = Frames(2);
  const World& w = app_->sim->world();
  const Eigen::Vector2d ext = w.Extent(), c = w.origin + ext / 2;
  const double ppm = 0.95 * std::min(kW / ext.x(), kH / ext.y());  // the documented fit rule
  const PlanarPose& t = app_->sim->true_pose();
  const double x = kW / 2.0 + (t.x - c.x()) * ppm, y = kH / 2.0 - (t.y - c.y()) * ppm;
  // Filled disc of the true colour (60, 220, 90) around the centre, world colours outside it.
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      EXPECT_TRUE(Near(img.at(int(x) + dx, int(y) + dy), 60, 220, 90, 4)) << dx << "," << dy;
  const double r = std::max(4.0, app_->edit.robot_radius * ppm);
  // Behind the robot, just beyond its disc, the colour is not the robot's fill.
  const int bx = int(x - (r + 4) * std::cos(t.yaw + 0.7)),
            by = int(y + (r + 4) * std::sin(t.yaw + 0.7));
  EXPECT_FALSE(Near(img.at(bx, by), 60, 220, 90, 4));
}

TEST_F(UiTest, WheelZoomsAboutTheMouse) {
  app_->panel_mode = PanelMode::kEnvironment;
  Frames(2);
  const World& w = app_->sim->world();
  const Eigen::Vector2d ext = w.Extent();
  const double fit = 0.95 * std::min(kW / ext.x(), kH / ext.y());  // the documented fit rule
  ASSERT_NEAR(app_->plan.pixels_per_metre, fit, 1e-9);
  const Eigen::Vector2d under = app_->plan.ToWorld(ImVec2(400, 300));
  RunScript("mouse 400 300\nwheel 2\n");
  // Two notches: 1.2^2 = 1.44 times the scale; the world point under the mouse stays there.
  EXPECT_NEAR(app_->plan.pixels_per_metre, fit * 1.44, 1e-9);
  const Eigen::Vector2d still = app_->plan.ToWorld(ImVec2(400, 300));
  EXPECT_NEAR(still.x(), under.x(), 1e-6);
  EXPECT_NEAR(still.y(), under.y(), 1e-6);
}

TEST_F(UiTest, FollowKeepsTheRobotAtTheCentreUntilDragged) {
  app_->panel_mode = PanelMode::kEnvironment;
  RunScript("click Follow\ndrive 1.0\nmouse 640 400\nwheel 3\n");
  ASSERT_TRUE(app_->follow_robot);
  const PlanarPose& t = app_->sim->true_pose();
  EXPECT_NEAR(app_->plan.center.x(), t.x, 1e-12);
  EXPECT_NEAR(app_->plan.center.y(), t.y, 1e-12);
  const World& w = app_->sim->world();
  const double fit = 0.95 * std::min(kW / w.Extent().x(), kH / w.Extent().y());
  EXPECT_NEAR(app_->plan.pixels_per_metre, fit * 1.728, 1e-9);  // 1.2^3, about the robot
  const RgbaImage img = Frames(2);
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)  // the true pose's filled disc at the canvas centre
      EXPECT_TRUE(Near(img.at(kW / 2 + dx, kH / 2 + dy), 60, 220, 90, 4)) << dx << "," << dy;
  // Dragging the view 120 px to the right moves the world with it and stops following.
  RunScript("drag \"Environment canvas\" 120 0\n");
  EXPECT_FALSE(app_->follow_robot);
  EXPECT_NEAR(app_->plan.center.x(), t.x - 120 / app_->plan.pixels_per_metre, 1e-3);
  EXPECT_NEAR(app_->plan.center.y(), t.y, 1e-9);
}

TEST_F(UiTest, ScriptedDriveMovesTheTruePoseByTheCommandedDistance) {
  const PlanarPose start = app_->sim->true_pose();
  RunScript("drive 0.7\n");
  const PlanarPose& t = app_->sim->true_pose();
  EXPECT_EQ(app_->sim->bumps(), 0);
  EXPECT_NEAR(t.x - start.x, 0.7 * std::cos(start.yaw), 1e-9);
  EXPECT_NEAR(t.y - start.y, 0.7 * std::sin(start.yaw), 1e-9);
  // 0.7 m in steps of at most max_step_distance (0.1 m): 7 more measurements.
  EXPECT_EQ(app_->sim->frames().size(), 1u + 7u);  // the window measures once when it opens
}

TEST_F(UiTest, KeysAndButtonsDrive) {
  const PlanarPose start = app_->sim->true_pose();
  const double step = app_->edit.max_step_distance;
  RunScript("key W\nkey W\nclick Back\nkey A\n");
  const PlanarPose& t = app_->sim->true_pose();
  EXPECT_NEAR(std::hypot(t.x - start.x, t.y - start.y), step, 1e-9);          // W, W, Back
  EXPECT_NEAR(WrapAngle(t.yaw - start.yaw), app_->edit.max_step_turn, 1e-9);  // A turns left
}

TEST_F(UiTest, FovSliderChangesTheRangeImage) {
  app_->panel_mode = PanelMode::kAll;
  app_->Measure();
  const RgbaImage before = Frames(2);
  const double hfov0 = app_->edit.camera.intrinsics.hfov;
  const auto rect = app_->FindWidget("Range image");
  ASSERT_TRUE(rect.has_value());
  // Click the slider at 80 % of its width: ImGui moves it there (10..170 deg).
  const RgbaImage after = RunScript("click camera.hfov 0.8 0.5\n");
  const double hfov1 = app_->edit.camera.intrinsics.hfov;
  EXPECT_GT(Rad2Deg(hfov1), 120.0);
  EXPECT_LT(Rad2Deg(hfov1), 150.0);
  EXPECT_NE(hfov0, hfov1);
  ASSERT_TRUE(app_->preview.has_value());
  EXPECT_DOUBLE_EQ(app_->preview_intrinsics.hfov, hfov1);
  int differ = 0, total = 0;
  for (int y = int(rect->min.y); y < int(rect->max.y); y += 2)
    for (int x = int(rect->min.x); x < int(rect->max.x); x += 2, ++total)
      if (std::abs(before.at(x, y)[0] - after.at(x, y)[0]) > 8) ++differ;
  EXPECT_GT(differ, total / 4) << differ << " of " << total;
}

TEST_F(UiTest, BrokenWorldFileShowsTheErrorAndKeepsTheOldWorld) {
  const std::string path = ::testing::TempDir() + "/broken_world.yaml";
  std::ofstream(path) << "walls: no_such_image.png\nscale: 0.025\n";
  const int cols = app_->sim->world().cols;
  const std::string source = app_->sim->world().source;
  std::string script =
      "click \"World file\"\nkey ctrl+A\nkey Backspace\ntype " + path + "\nclick \"Load world\"\n";
  const RgbaImage img = RunScript(script);
  EXPECT_TRUE(app_->status_is_error);
  EXPECT_NE(app_->status.find("no_such_image.png"), std::string::npos) << app_->status;
  EXPECT_EQ(app_->sim->world().cols, cols);
  EXPECT_EQ(app_->sim->world().source, source);
  EXPECT_EQ(app_->world_path, path);  // the text field took the typed path
  // The message is on screen, in the error colour (255, 89, 77).
  const auto rect = app_->FindWidget("Status");
  ASSERT_TRUE(rect.has_value());
  int red = 0;
  for (int y = int(rect->min.y); y < int(rect->max.y); ++y)
    for (int x = int(rect->min.x); x < int(rect->max.x); ++x)
      if (img.at(x, y)[0] > 180 && img.at(x, y)[1] < 120) ++red;
  EXPECT_GT(red, 30);
  // The simulation still works in the old world.
  app_->Measure();
  EXPECT_FALSE(app_->sim->last_measurement().range.empty());
}

#ifdef CEILSIM_HAS_SWEEP
TEST_F(UiTest, SaveAsSweepBaseWritesTheScenarioAndASpecThatExpands) {
  const std::string dir = ::testing::TempDir() + "/sweep_base_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  app_->scenario_path = dir + "/tuned.yaml";
  std::snprintf(app_->scenario_field, sizeof app_->scenario_field, "%s",
                app_->scenario_path.c_str());
  app_->edit.localization.scan_information_share = 0.2;
  app_->edit.camera.intrinsics.width = 160;
  RunScript("click \"Save as sweep base\"\n");
  EXPECT_FALSE(app_->status_is_error) << app_->status;
  ASSERT_TRUE(std::filesystem::exists(dir + "/tuned_sweep.yaml")) << app_->status;
  const std::vector<sweep::SweepRun> runs =
      sweep::ExpandRuns(sweep::LoadSweepSpec(dir + "/tuned_sweep.yaml"));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].seed, app_->edit.seed);
  EXPECT_EQ(runs[0].values[0].first, "localization.scan_information_share");
  EXPECT_EQ(runs[0].values[0].second, "0.2");
  const Scenario s = ParseScenario(runs[0].scenario_yaml, "run");
  EXPECT_EQ(s.camera.intrinsics.width, 160);
  EXPECT_DOUBLE_EQ(s.localization.scan_information_share, 0.2);
}
#endif

TEST_F(UiTest, BadScriptsNameTheLine) {
  EXPECT_THROW(ParseScript("wait 1\nfly 3\n", "s.txt"), InputError);
  try {
    ParseScript("wait 1\ndrive far\n", "s.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.txt:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseScript("set camera.nothing 3\n", "s"), InputError);
  EXPECT_THROW(ParseScript("key NoSuchKey\n", "s"), InputError);
  Frames(1);
  ScriptRunner r(ParseScript("click \"No such button\"\n", "s"));
  EXPECT_THROW(r.Advance(*app_, context_->feeder()), InputError);
}

}  // namespace
}  // namespace ceilsim::gui
