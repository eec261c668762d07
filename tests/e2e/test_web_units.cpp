// Unit tests of app/web's pieces that need no browser: the JSON reader, input batches, the token.
#include <gtest/gtest.h>

#include "ceilsim/core/error.h"
#include "web/access_token.h"
#include "web/browser_input.h"
#include "web/frame_hub.h"
#include "web/input_sequencer.h"
#include "web/json_value.h"

namespace ceilsim::web {
namespace {

TEST(JsonValue, ParsesNestedValues) {
  const JsonValue v = ParseJson(R"( {"a": [1, -2.5e2, true, null], "b": {"c": "x\u00e9\n"}} )");
  const auto& a = v.Find("a")->AsArray("a");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0].AsNumber("a0"), 1.0);
  EXPECT_EQ(a[1].AsNumber("a1"), -250.0);
  EXPECT_TRUE(a[2].AsBool("a2"));
  EXPECT_TRUE(a[3].is_null());
  EXPECT_EQ(v.Find("b")->Find("c")->AsString("c"), "x\xc3\xa9\n");
}

TEST(JsonValue, DecodesSurrogatePairs) {
  EXPECT_EQ(ParseJson(R"("\ud83d\ude00")").AsString("s"), "\xf0\x9f\x98\x80");
}

TEST(JsonValue, RejectsWhatRfc8259Forbids) {
  for (const char* bad : {"", "{", "[1,]", "{\"a\":1,}", "01", "1.", ".5", "+1", "NaN", "1e999", "'a'",
                          "{\"a\":1 \"b\":2}", "{\"a\":1,\"a\":2}", "\"\\x\"", "\"a", "\"\x01\"", "[1] 2",
                          "\"\\ud800\"", "\"\xc3\"", "\"\xc0\xaf\"", "\"\xed\xa0\x80\"", "tru", "nul", "//1"}) {
    EXPECT_THROW(ParseJson(bad), InputError) << bad;
  }
}

TEST(JsonValue, BoundsDepthAndSize) {
  JsonLimits l;
  l.max_depth = 3;
  EXPECT_NO_THROW(ParseJson("[[[1]]]", l));
  EXPECT_THROW(ParseJson("[[[[1]]]]", l), InputError);
  l.max_bytes = 4;
  EXPECT_THROW(ParseJson("[1,2]", l), InputError);
  EXPECT_THROW(ParseJson(std::string(100000, '[')), InputError);  // default depth 16: no stack overflow
}

TEST(JsonValue, TypedAccessorsNameTheField) {
  const JsonValue v = ParseJson(R"({"n": 2.5})");
  try {
    v.Find("n")->AsInt("drive", 0, 10);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("drive"), std::string::npos);
  }
  EXPECT_THROW(v.Find("n")->AsString("n"), InputError);
  EXPECT_EQ(JsonQuote("a\"b\\\x01"), "\"a\\\"b\\\\\\u0001\"");
}

TEST(BrowserInput, KeepsOrderAndMapsKeys) {
  const InputBatch b = ParseInputBatch(R"([
    {"t":"move","x":10.5,"y":20},
    {"t":"button","button":0,"down":true,"mods":1},
    {"t":"button","button":0,"down":false},
    {"t":"key","code":"KeyW","down":true,"mods":2},
    {"t":"key","code":"F13","down":true},
    {"t":"text","text":"a\u00e9"},
    {"t":"wheel","dx":0,"dy":-1.5},
    {"t":"resize","width":1280,"height":800}])");
  using T = gui::InputEvent::Type;
  ASSERT_EQ(b.events.size(), 8u);  // F13 dropped, text split into two code points
  EXPECT_EQ(b.unknown_keys, 1);
  EXPECT_EQ(b.events[0].type, T::kMouseMove);
  EXPECT_EQ(b.events[0].x, 10.5);
  EXPECT_EQ(b.events[1].type, T::kMouseButton);
  EXPECT_TRUE(b.events[1].down);
  EXPECT_EQ(b.events[1].mods, gui::mod::kShift);
  EXPECT_FALSE(b.events[2].down);
  EXPECT_EQ(b.events[3].key, 'W');
  EXPECT_EQ(b.events[3].mods, gui::mod::kControl);
  EXPECT_EQ(b.events[4].codepoint, uint32_t('a'));
  EXPECT_EQ(b.events[5].codepoint, 0xE9u);
  EXPECT_EQ(b.events[6].y, -1.5);
  EXPECT_EQ(b.events[7].width, 1280);
}

TEST(BrowserInput, BrowserCodes) {
  EXPECT_EQ(KeyFromBrowserCode("KeyA"), 'A');
  EXPECT_EQ(KeyFromBrowserCode("Digit7"), '7');
  EXPECT_EQ(KeyFromBrowserCode("ArrowLeft"), gui::key::kLeft);
  EXPECT_EQ(KeyFromBrowserCode("ShiftRight"), gui::key::kRightShift);
  EXPECT_EQ(KeyFromBrowserCode("Enter"), gui::key::kEnter);
  EXPECT_EQ(KeyFromBrowserCode("Keya"), -1);
  EXPECT_EQ(KeyFromBrowserCode("KeyAB"), -1);
}

TEST(BrowserInput, RejectsMalformedBatches) {
  for (const char* bad : {"{}", "[1]", "[{}]", R"([{"t":"fly"}])", R"([{"t":"move","x":1}])",
                          R"([{"t":"move","x":"1","y":2}])", R"([{"t":"move","x":1e6,"y":2}])",
                          R"([{"t":"button","button":3,"down":true}])", R"([{"t":"button","button":0}])",
                          R"([{"t":"key","code":"KeyW","down":1}])", R"([{"t":"key","code":"KeyW","down":true,"mods":16}])",
                          R"([{"t":"resize","width":8,"height":100}])", R"([{"t":"resize","width":100.5,"height":100}])",
                          R"([{"t":"wheel","dx":0,"dy":500}])", R"([[[[1]]]])"}) {
    EXPECT_THROW(ParseInputBatch(bad), InputError) << bad;
  }
  InputLimits l;
  l.max_events = 2;
  EXPECT_THROW(ParseInputBatch(R"([{"t":"move","x":1,"y":1},{"t":"move","x":1,"y":1},{"t":"move","x":1,"y":1}])", l),
               InputError);
  EXPECT_THROW(ParseInputBatch("[" + std::string(70000, ' ') + "]"), InputError);  // > 64 KiB
}

TEST(AccessToken, ConstantTimeCompareAndCarriers) {
  EXPECT_TRUE(ConstantTimeEquals("abcdefgh", "abcdefgh"));
  EXPECT_FALSE(ConstantTimeEquals("abcdefgh", "abcdefgx"));
  EXPECT_FALSE(ConstantTimeEquals("abcdefgh", "abcdefg"));
  EXPECT_FALSE(ConstantTimeEquals("", "a"));
  EXPECT_EQ(CookieValue("a=1; ceilsim_token=xyz; b=2", "ceilsim_token"), "xyz");
  EXPECT_EQ(CookieValue("xceilsim_token=no", "ceilsim_token"), "");
  EXPECT_TRUE(TokenAccepted("tok12345", "Bearer tok12345", "", ""));
  EXPECT_TRUE(TokenAccepted("tok12345", "", "tok12345", ""));
  EXPECT_TRUE(TokenAccepted("tok12345", "", "", "ceilsim_token=tok12345"));
  EXPECT_FALSE(TokenAccepted("tok12345", "Bearer tok1234", "tok123456", "ceilsim_token=tok"));
  EXPECT_FALSE(TokenAccepted("tok12345", "Basic tok12345", "", ""));
  EXPECT_TRUE(TokenAccepted("", "", "", ""));
  EXPECT_NO_THROW(ValidateToken("abc-DEF_123.x~"));
  EXPECT_THROW(ValidateToken("short"), InputError);
  EXPECT_THROW(ValidateToken("has space in it"), InputError);
  EXPECT_THROW(ValidateToken("semi;colon;"), InputError);
}

TEST(FrameHub, LatestFrameWins) {
  FrameHub hub;
  EXPECT_EQ(hub.WaitNewer(0, std::chrono::milliseconds(1)), nullptr);
  hub.Publish(2, 1, "one");
  hub.Publish(4, 3, "two");
  auto f = hub.WaitNewer(0, std::chrono::milliseconds(1));  // a slow viewer skips "one"
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->sequence, 2u);
  EXPECT_EQ(f->jpeg, "two");
  EXPECT_EQ(f->width, 4);
  EXPECT_EQ(hub.WaitNewer(2, std::chrono::milliseconds(1)), nullptr);
  hub.Close();
  EXPECT_EQ(hub.WaitNewer(0, std::chrono::milliseconds(1000)), nullptr);  // at once once closed
}

}  // namespace
}  // namespace ceilsim::web

namespace ceilsim::web {
namespace {

std::vector<gui::InputEvent> Moves(std::initializer_list<double> xs) {
  std::vector<gui::InputEvent> v;
  for (double x : xs) v.push_back(gui::InputEvent::MouseMove(x, 0));
  return v;
}
std::vector<double> Xs(const std::vector<gui::InputEvent>& v) {
  std::vector<double> xs;
  for (const auto& e : v) xs.push_back(e.x);
  return xs;
}

TEST(InputSequencer, ReordersOvertakingBatches) {
  InputSequencer s;
  const auto t = InputSequencer::Clock::now();
  EXPECT_EQ(Xs(s.Accept("p", 1, Moves({1, 2}), t)), (std::vector<double>{1, 2}));
  EXPECT_TRUE(s.Accept("p", 3, Moves({5}), t).empty());  // 2 is missing: 3 waits
  EXPECT_EQ(Xs(s.Accept("p", 2, Moves({3, 4}), t)), (std::vector<double>{3, 4, 5}));
  EXPECT_TRUE(s.Accept("p", 2, Moves({9}), t).empty());  // duplicate
  EXPECT_EQ(Xs(s.Accept("q", 1, Moves({7}), t)), (std::vector<double>{7}));  // pages are independent
}

TEST(InputSequencer, SkipsAGapThatStaysOpen) {
  InputSequencer s(std::chrono::milliseconds(500), 16);
  const auto t = InputSequencer::Clock::now();
  EXPECT_TRUE(s.Accept("p", 2, Moves({2}), t).empty());
  // 1 never comes; 600 ms later the next batch releases both in order.
  EXPECT_EQ(Xs(s.Accept("p", 3, Moves({3}), t + std::chrono::milliseconds(600))), (std::vector<double>{2, 3}));
  EXPECT_TRUE(s.Accept("p", 1, Moves({1}), t + std::chrono::milliseconds(700)).empty());  // too late
}

}  // namespace
}  // namespace ceilsim::web
