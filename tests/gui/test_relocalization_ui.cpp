// Being lost in the window: "Tell lost" (the `lost` script action) starts the relocalization
// search, one recovery frame (a turn in place) per UI frame; the environment panel draws the
// search's particles in kParticleColor at their pixels by the documented fit rule, and nothing
// there with the Hypotheses toggle off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

class RelocalizationUiTest : public ::testing::Test {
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
    s.camera.intrinsics.width = 160;
    s.camera.intrinsics.height = 120;
    app_ = std::make_unique<UiApp>(s);
    app_->panel_mode = PanelMode::kEnvironment;
    app_->show_fov = false;
  }
  void TearDown() override { app_.reset(); }

  RgbaImage Frames(int n) {
    RgbaImage img;
    for (int i = 0; i < n; ++i) context_->Frame([&] { app_->Draw(); }, i == n - 1 ? &img : nullptr);
    return img;
  }
  // The fit rule (docs/gui.md): the world's extent centred at 0.95 * min(W / x, H / y) px/m.
  std::pair<int, int> Pixel(double x, double y) const {
    const World& w = app_->sim->world();
    const Eigen::Vector2d ext = w.Extent(), c = w.origin + ext / 2;
    const double ppm = 0.95 * std::min(kW / ext.x(), kH / ext.y());
    return {int(std::floor(kW / 2.0 + (x - c.x()) * ppm)),
            int(std::floor(kH / 2.0 - (y - c.y()) * ppm))};
  }
  // Particles drawn, and how many of them show the particle colour (cyan: green and blue well
  // above red, whatever the world's colour under the alpha).
  std::pair<int, int> CyanAtParticles(const RgbaImage& img) const {
    const Simulation& sim = *app_->sim;
    int n = 0, cyan = 0;
    const auto& particles = app_->reloc_loop->hypotheses();
    const size_t stride = std::max<size_t>(1, particles.size() / 3000);
    for (size_t i = 0; i < particles.size(); i += stride * 7) {
      const relocalization::Particle& p = particles[i];
      bool near_robot = false;
      for (const PlanarPose& q : {sim.true_pose(), sim.robot().Estimate()})
        near_robot = near_robot || std::hypot(p.x - q.x, p.y - q.y) < 0.4;
      const auto [u, v] = Pixel(p.x, p.y);
      if (near_robot || u < 1 || v < 40 || u >= kW - 1 || v >= kH - 70) continue;
      ++n;
      const uint8_t* c = img.at(u, v);
      cyan += c[1] > c[0] + 60 && c[2] > c[0] + 60;
    }
    return {n, cyan};
  }

  static PlatformOsmesa* platform_;
  static GuiContext* context_;
  std::unique_ptr<UiApp> app_;
};
PlatformOsmesa* RelocalizationUiTest::platform_ = nullptr;
GuiContext* RelocalizationUiTest::context_ = nullptr;

TEST_F(RelocalizationUiTest, ToldLostTheSearchTurnsTheRobotAndItsParticlesAreDrawn) {
  app_->QueueMotion(Motion::Kind::kTurn, 2 * kPi);  // a map of the start room
  for (int i = 0; i < 200 && app_->Busy(); ++i) Frames(1);
  ASSERT_FALSE(app_->Busy());
  app_->TellLost();  // the button and the `lost` script action
  ASSERT_TRUE(app_->reloc_loop->searching()) << app_->status;
  EXPECT_TRUE(app_->sim->lost());
  EXPECT_TRUE(app_->Busy());  // scripts wait for the search
  ASSERT_EQ(app_->reloc_loop->events().size(), 1u);
  EXPECT_EQ(app_->reloc_loop->events()[0].cause, "told lost");
  const double yaw = app_->sim->true_pose().yaw;
  const RgbaImage on = Frames(1);                              // one recovery frame, then the panel
  ASSERT_TRUE(app_->reloc_loop->searching()) << app_->status;  // found needs >= 300 deg seen
  EXPECT_NEAR(WrapAngle(app_->sim->true_pose().yaw - yaw), Deg2Rad(36.0), 1e-9);
  EXPECT_NE(app_->status.find("Lost: relocalizing, frame 2"), std::string::npos) << app_->status;
  const auto [n_on, cyan_on] = CyanAtParticles(on);
  EXPECT_GT(n_on, 100);
  EXPECT_GE(cyan_on, 0.95 * n_on) << cyan_on << " of " << n_on;
  app_->show_hypotheses = false;
  const RgbaImage off = Frames(1);
  ASSERT_TRUE(app_->reloc_loop->searching());
  const auto [n_off, cyan_off] = CyanAtParticles(off);
  EXPECT_GT(n_off, 100);
  EXPECT_EQ(cyan_off, 0);
  app_->ResetRobot();  // drops the search
  EXPECT_FALSE(app_->reloc_loop->searching());
  EXPECT_FALSE(app_->sim->lost());
}

TEST(RelocalizationScriptTest, LostTakesNoArgument) {
  EXPECT_EQ(ParseScript("lost\n", "s").actions.size(), 1u);
  try {
    ParseScript("lost 2\n", "s");
    FAIL() << "accepted 'lost 2'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s:1: 'lost' takes 0 argument(s), got 1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ceilsim::gui
