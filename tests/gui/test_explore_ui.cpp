// Exploration in the window: the `explore` script action (what the Explore toggle does, one
// step a frame) and the environment panel's overlay of the explorer's grid, frontiers and plan,
// checked at pixels worked out from the documented fit rule: an occupied cell is drawn in
// kGridOccupiedColor, a frontier cell in kFrontierColor, a free cell is the world's colour
// blended with kGridFreeColor at its alpha, and the plan is a kPlanColor line through its cells.
#include <gtest/gtest.h>
#include <stb_image.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "ceilsim/core/error.h"
#include "gui/gui_context.h"
#include "gui/platform_osmesa.h"
#include "gui/ui_app.h"
#include "gui/ui_script.h"

namespace ceilsim::gui {
namespace {

constexpr int kW = 640, kH = 480;

class ExploreUiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    platform_ = new PlatformOsmesa(kW, kH);
    context_ = new GuiContext(*platform_, 1.0 / 30.0);
  }
  static void TearDownTestSuite() {
    delete context_;
    delete platform_;
  }
  void SetUp() override {
    Scenario s = DefaultScenario();
    s.camera.intrinsics.width = 160;  // as `ceilsim explore` measures (fast enough for a test)
    s.camera.intrinsics.height = 120;
    app_ = std::make_unique<UiApp>(s);
    app_->panel_mode = PanelMode::kEnvironment;
    app_->show_fov = false;  // the translucent wedge would tint the pixels checked below
  }
  void TearDown() override { app_.reset(); }

  RgbaImage Frames(int n) {
    RgbaImage img;
    for (int i = 0; i < n; ++i) context_->Frame([&] { app_->Draw(); }, i == n - 1 ? &img : nullptr);
    return img;
  }
  void RunScript(const std::string& text) {
    Frames(1);
    ScriptRunner runner(ParseScript(text, "test"));
    for (int i = 0; i < 500 && runner.Advance(*app_, context_->feeder()); ++i) Frames(1);
    EXPECT_TRUE(runner.done());
  }
  // The pixel of world point p by the fit rule (docs/gui.md): the world's extent centred at
  // 0.95 * min(W / extent_x, H / extent_y) pixels per metre.
  std::pair<int, int> Pixel(const Eigen::Vector2d& p) const {
    const World& w = app_->sim->world();
    const Eigen::Vector2d ext = w.Extent(), c = w.origin + ext / 2;
    const double ppm = 0.95 * std::min(kW / ext.x(), kH / ext.y());
    return {int(std::floor(kW / 2.0 + (p.x() - c.x()) * ppm)),
            int(std::floor(kH / 2.0 - (p.y() - c.y()) * ppm))};
  }
  // Away from what is drawn over the overlay: the robot discs (0.2 m, at the true and the
  // estimated pose) and the trails (1.5 px lines, 0.03 m here).
  bool Clear(const Eigen::Vector2d& p) const {
    const Simulation& sim = *app_->sim;
    for (const PlanarPose& q : {sim.true_pose(), sim.robot().Estimate()})
      if ((p - Eigen::Vector2d(q.x, q.y)).norm() < 0.3) return false;
    for (const auto* trail : {&sim.true_trail(), &sim.estimate_trail()})
      for (size_t i = 1; i < trail->size(); ++i) {
        const Eigen::Vector2d a((*trail)[i - 1].x, (*trail)[i - 1].y),
            b((*trail)[i].x, (*trail)[i].y);
        const double t = (b - a).squaredNorm() > 0
                             ? std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0)
                             : 0;
        if ((p - (a + t * (b - a))).norm() < 0.06) return false;
      }
    return true;
  }
  int ClearPlanCells() const {
    int n = 0;
    for (const GridCell& c : app_->explorer->plan().cells)
      n += Clear(app_->explorer->grid().Centre(c));
    return n;
  }

  static PlatformOsmesa* platform_;
  static GuiContext* context_;
  std::unique_ptr<UiApp> app_;
};
PlatformOsmesa* ExploreUiTest::platform_ = nullptr;
GuiContext* ExploreUiTest::context_ = nullptr;

int Channel(ImU32 c, int shift) { return int((c >> shift) & 0xFF); }
bool Is(const uint8_t* p, ImU32 c, int tol) {
  return std::abs(p[0] - Channel(c, IM_COL32_R_SHIFT)) <= tol &&
         std::abs(p[1] - Channel(c, IM_COL32_G_SHIFT)) <= tol &&
         std::abs(p[2] - Channel(c, IM_COL32_B_SHIFT)) <= tol;
}

TEST_F(ExploreUiTest, GridFrontiersAndPlanAreDrawnWhereTheCellsAre) {
  // The spin in place (36 turns of 10 deg) and a few motions along the first plan, then on
  // until the plan runs clear of the robot (deterministic: the same seed, the same steps).
  RunScript("explore 40\n");
  ASSERT_TRUE(app_->explorer);
  const Explorer& ex = *app_->explorer;
  EXPECT_EQ(ex.steps(), 40);
  for (int i = 0; i < 80 && !(ex.has_goal() && ClearPlanCells() >= 6); ++i)
    RunScript("explore 1\n");
  ASSERT_TRUE(ex.has_goal());
  ASSERT_GE(ClearPlanCells(), 6);
  EXPECT_EQ(app_->sim->bumps(), 0);
  const RgbaImage on = Frames(2);
  app_->show_grid = false;
  const RgbaImage off = Frames(2);
  app_->show_grid = true;
  const OccupancyGrid& g = ex.grid();

  // Occupied cells whose 4-neighbours are not frontier cells: the pixel at the cell centre.
  int occupied = 0, occupied_ok = 0, frontier = 0, frontier_ok = 0, free = 0, free_ok = 0;
  std::vector<uint8_t> is_frontier(size_t(g.cols()) * g.rows(), 0);
  for (const Frontier& f : ex.frontiers())
    for (const GridCell& c : f.cells) is_frontier[g.Index(c)] = 1;
  const Eigen::Vector2d goal = g.Centre(ex.goal());
  auto near_plan = [&](const Eigen::Vector2d& p) {
    for (const GridCell& c : ex.plan().cells)
      if ((g.Centre(c) - p).norm() < 0.15) return true;
    return (p - goal).norm() < 0.3;
  };
  for (int y = g.touched_lo().y + 1; y < g.touched_hi().y; ++y)
    for (int x = g.touched_lo().x + 1; x < g.touched_hi().x; ++x) {
      const GridCell c{x, y};
      const Eigen::Vector2d p = g.Centre(c);
      if (!Clear(p) || near_plan(p)) continue;
      const auto [u, v] = Pixel(p);
      if (u < 0 || v < 0 || u >= kW || v >= kH || v < 40) continue;  // the toggles' row
      if (u > kW - 160 && v < 100) continue;                         // the grid's legend
      if (u < 210 && v > kH - 70) continue;                          // the poses' legend
      const CellState s = g.State(c);
      if (is_frontier[g.Index(c)]) {
        ++frontier;
        frontier_ok += Is(on.at(u, v), kFrontierColor, 2);
      } else if (s == CellState::kOccupied) {
        ++occupied;
        occupied_ok += Is(on.at(u, v), kGridOccupiedColor, 2);
      } else if (s == CellState::kFree && (x + y) % 7 == 0) {
        // Alpha blending: out = src * a + dst * (1 - a), dst = the pixel with the grid hidden.
        ++free;
        const double a = Channel(kGridFreeColor, IM_COL32_A_SHIFT) / 255.0;
        const uint8_t* d = off.at(u, v);
        const uint8_t* o = on.at(u, v);
        bool ok = true;
        const int shifts[3] = {IM_COL32_R_SHIFT, IM_COL32_G_SHIFT, IM_COL32_B_SHIFT};
        for (int k = 0; k < 3; ++k)
          ok = ok &&
               std::abs(o[k] - (Channel(kGridFreeColor, shifts[k]) * a + d[k] * (1 - a))) <= 2.5;
        free_ok += ok;
      }
    }
  // A cell is 0.05 m, about 2.3 px here: its centre pixel is inside it; a few cells lie under a
  // neighbour's rounding, so most (not all) must match.
  EXPECT_GT(occupied, 100);
  EXPECT_GE(occupied_ok, 0.9 * occupied) << occupied_ok << " of " << occupied;
  EXPECT_GT(frontier, 20);
  EXPECT_GE(frontier_ok, 0.9 * frontier) << frontier_ok << " of " << frontier;
  EXPECT_GT(free, 200);
  EXPECT_GE(free_ok, 0.95 * free) << free_ok << " of " << free;

  // The plan: the pixel at each plan cell away from the robot is the plan colour; with the grid
  // hidden it is not.
  int plan = 0, plan_ok = 0, plan_off = 0;
  for (const GridCell& c : ex.plan().cells) {
    const Eigen::Vector2d p = g.Centre(c);
    if (!Clear(p)) continue;
    const auto [u, v] = Pixel(p);
    ++plan;
    plan_ok += Is(on.at(u, v), kPlanColor, 40) || Is(on.at(u + 1, v), kPlanColor, 40) ||
               Is(on.at(u, v + 1), kPlanColor, 40);
    plan_off += Is(off.at(u, v), kPlanColor, 40);
  }
  EXPECT_GE(plan, 6);
  EXPECT_GE(plan_ok, plan - 1) << plan_ok << " of " << plan;
  EXPECT_EQ(plan_off, 0);
}

TEST_F(ExploreUiTest, ToggleStepsInThePlayLoopAndResetDropsTheExplorer) {
  // The toggle (by its widget, as a click) explores at steps_per_second: at 30 UI frames/s and
  // 10 steps/s, one explorer step every third frame.
  app_->panel_mode = PanelMode::kAll;  // the toggle is in the Controls panel
  RunScript("click Explore\nwait 30\n");
  ASSERT_TRUE(app_->explorer);
  EXPECT_TRUE(app_->exploring);
  const int steps = app_->explorer->steps();
  EXPECT_GE(steps, 9);
  EXPECT_LE(steps, 12);
  RunScript("click Explore\nwait 9\n");  // off: no more steps
  EXPECT_FALSE(app_->exploring);
  EXPECT_LE(app_->explorer->steps(), steps + 1);
  app_->ResetRobot();
  EXPECT_FALSE(app_->explorer);
}

TEST_F(ExploreUiTest, StatusLineTellsWhenTheExplorerItselfFindsItIsLost) {
  // The explorer judges its own frames with the window's loop: told lost during the first spin,
  // its next frame starts an episode, and the status line names the step and the cause (before,
  // it said "Exploring" throughout). The window then runs the search before anything else moves.
  RunScript("explore 10\n");
  ASSERT_TRUE(app_->explorer);
  ASSERT_EQ(app_->explorer->steps(), 10);
  EXPECT_EQ(app_->status.find("lost"), std::string::npos) << app_->status;
  app_->sim->TellLost();  // the flag only: the explorer's next measurement sees it
  app_->QueueExploreSteps(1);
  Frames(1);
  const Explorer& ex = *app_->explorer;
  ASSERT_EQ(ex.lost_episodes().size(), 1u);
  EXPECT_EQ(ex.lost_episodes()[0].step, 10);
  EXPECT_EQ(ex.lost_episodes()[0].cause, "told lost");
  EXPECT_EQ(app_->status, "Exploring: lost at step 10 (told lost): relocalizing");
  EXPECT_TRUE(app_->reloc_loop->searching());
  // Told once: the same episode is not told again.
  size_t told = 1;
  int resumed = 0;
  EXPECT_EQ(ExplorerLostStatus(ex, &told, &resumed), "");
  EXPECT_EQ(told, 1u);
}

TEST_F(ExploreUiTest, BadExploreLinesNameTheLine) {
  for (const char* bad : {"explore\n", "explore -3\n", "explore 2.5\n", "explore sideways\n"}) {
    try {
      ParseScript(std::string("wait 1\n") + bad, "s.txt");
      ADD_FAILURE() << "no error for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("s.txt:2"), std::string::npos) << e.what();
    }
  }
}

// The same through `ceilsim snapshot`, as a user scripts it: after 40 explorer steps the
// environment panel holds the grid's occupied cells (far more magenta pixels than the legend's
// swatch) and the plan; a bad explore line exits with code 2 naming the line.
int Shell(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  std::string text;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) text.append(buf, n);
  const int status = pclose(p);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ExploreSnapshotCli, ScriptedExplorationDrawsTheGridAndThePlan) {
  const std::string dir = ::testing::TempDir(), script = dir + "/explore_snapshot.txt";
  const std::string scenario = dir + "/explore_snapshot.yaml";
  std::ofstream(scenario) << "camera:\n  width: 160\n  height: 120\n";  // as the test above
  std::ofstream(script) << "click FOV\nexplore 40\n";  // FOV off: its wedge would tint the plan
  const std::string png = dir + "/explore_snapshot.png", bin = CEILSIM_BINARY;
  std::string out;
  ASSERT_EQ(Shell(bin + " snapshot --size 480x360 --panel environment --scenario " + scenario +
                      " --script " + script + " --out " + png,
                  &out),
            0)
      << out;
  int w = 0, h = 0, comp = 0;
  unsigned char* img = stbi_load(png.c_str(), &w, &h, &comp, 3);
  ASSERT_NE(img, nullptr);
  int magenta = 0, red = 0;
  for (int i = 0; i < w * h; ++i) {
    const uint8_t* p = img + 3 * i;
    magenta += Is(p, kGridOccupiedColor, 2);
    red += Is(p, kPlanColor, 2);
  }
  stbi_image_free(img);
  EXPECT_GT(magenta, 400);  // the legend's swatch is 10 x 9 pixels
  EXPECT_GT(red,
            90 + 30);  // the swatch, the plan's line (9 cells clear of the robot) and the goal ring

  std::ofstream(script) << "explore -3\n";
  EXPECT_EQ(Shell(bin + " snapshot --script " + script + " --out " + png, &out), 2);
  EXPECT_NE(out.find("explore_snapshot.txt:1"), std::string::npos) << out;
}

}  // namespace
}  // namespace ceilsim::gui
