// The platform layer off-screen: an OSMesa 3.3 core context renders ImGui frames that read back
// with the expected pixels, and input pushed in one burst reaches ImGui without losing a click.
#include <gtest/gtest.h>
#include <imgui.h>

#include "gui/gui_context.h"
#include "gui/platform_osmesa.h"

namespace ceilsim::gui {
namespace {

// A borderless full-screen window with a filled rectangle and a button at known pixels.
struct TestUi {
  int clicks = 0;
  void operator()() {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
    ImGui::Begin("t", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground);
    ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(10, 20), ImVec2(30, 40), IM_COL32(255, 0, 0, 255));
    ImGui::SetCursorScreenPos(ImVec2(100, 100));
    if (ImGui::Button("press", ImVec2(60, 30))) ++clicks;
    ImGui::End();
  }
};

class PlatformTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    platform_ = new PlatformOsmesa(200, 150);
    context_ = new GuiContext(*platform_, 1.0 / 60.0);
  }
  static void TearDownTestSuite() {
    delete context_;
    delete platform_;
  }
  static PlatformOsmesa* platform_;
  static GuiContext* context_;
};
PlatformOsmesa* PlatformTest::platform_ = nullptr;
GuiContext* PlatformTest::context_ = nullptr;

TEST_F(PlatformTest, RendersPixelsWhereImGuiDrewThem) {
  TestUi ui;
  RgbaImage frame;
  context_->Frame(std::ref(ui));
  context_->Frame(std::ref(ui), &frame);
  ASSERT_EQ(frame.width, 200);
  ASSERT_EQ(frame.height, 150);
  // Inside the red rectangle (rows counted from the top).
  const uint8_t* in = frame.at(20, 30);
  EXPECT_EQ(in[0], 255);
  EXPECT_EQ(in[1], 0);
  EXPECT_EQ(in[2], 0);
  // Just outside it: the clear colour (0.10, 0.10, 0.11) -> 26, 26, 28.
  const uint8_t* out = frame.at(35, 30);
  EXPECT_NEAR(out[0], 26, 1);
  EXPECT_NEAR(out[2], 28, 1);
}

TEST_F(PlatformTest, PressAndReleaseInOneBurstIsOneClick) {
  TestUi ui;
  // The window must exist before it can be hovered: CTest runs each test in a fresh process.
  context_->Frame(std::ref(ui));
  context_->Frame(std::ref(ui));
  platform_->PushEvent(InputEvent::MouseMove(130, 115));
  platform_->PushEvent(InputEvent::MouseButton(0, true));
  platform_->PushEvent(InputEvent::MouseButton(0, false));
  platform_->PushEvent(InputEvent::MouseMove(5, 5));
  for (int i = 0; i < 5; ++i) context_->Frame(std::ref(ui));
  EXPECT_EQ(ui.clicks, 1);
  EXPECT_TRUE(context_->feeder().Idle());
  // Two clicks in one burst: two clicks over the following frames.
  for (int i = 0; i < 2; ++i) {
    platform_->PushEvent(InputEvent::MouseMove(130, 115));
    platform_->PushEvent(InputEvent::MouseButton(0, true));
    platform_->PushEvent(InputEvent::MouseButton(0, false));
  }
  for (int i = 0; i < 8; ++i) context_->Frame(std::ref(ui));
  EXPECT_EQ(ui.clicks, 3);
}

TEST_F(PlatformTest, ResizeEventChangesTheFramebuffer) {
  TestUi ui;
  platform_->PushEvent(InputEvent::Resize(320, 96));
  RgbaImage frame;
  context_->Frame(std::ref(ui), &frame);
  EXPECT_EQ(frame.width, 320);
  EXPECT_EQ(frame.height, 96);
  EXPECT_EQ(frame.at(20, 30)[0], 255);
  platform_->PushEvent(InputEvent::Resize(200, 150));
  context_->Frame(std::ref(ui));
}

TEST(KeyNames, ParseGlfwCodes) {
  EXPECT_EQ(key::FromName("w"), 'W');
  EXPECT_EQ(key::FromName("Enter"), key::kEnter);
  EXPECT_EQ(key::FromName("left"), key::kLeft);
  EXPECT_EQ(key::FromName("nonsense"), -1);
}

}  // namespace
}  // namespace ceilsim::gui
