// Unit tests of app/web's pieces that need no browser: the JSON reader, input batches, the token,
// the frame hub and delta frames, the input sequencer.
#include <gtest/gtest.h>

#include "ceilsim/core/error.h"
#include "web/access_token.h"
#include "web/browser_input.h"
#include "web/frame_delta.h"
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
  for (const char* bad : {"",
                          "{",
                          "[1,]",
                          "{\"a\":1,}",
                          "01",
                          "1.",
                          ".5",
                          "+1",
                          "NaN",
                          "1e999",
                          "'a'",
                          "{\"a\":1 \"b\":2}",
                          "{\"a\":1,\"a\":2}",
                          "\"\\x\"",
                          "\"a",
                          "\"\x01\"",
                          "[1] 2",
                          "\"\\ud800\"",
                          "\"\xc3\"",
                          "\"\xc0\xaf\"",
                          "\"\xed\xa0\x80\"",
                          "tru",
                          "nul",
                          "//1"}) {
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
  EXPECT_THROW(ParseJson(std::string(100000, '[')),
               InputError);  // default depth 16: no stack overflow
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

std::string JsonError(std::string_view text, const JsonLimits& limits = {}) {
  try {
    ParseJson(text, limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonValue, SizeLimitIsExactAndNamed) {
  JsonLimits l;
  l.max_bytes = 5;
  EXPECT_NO_THROW(ParseJson("[1,2]", l));  // 5 bytes: at the limit
  EXPECT_EQ(JsonError("[1,2] ", l), "JSON: body of 6 bytes exceeds the limit of 5");
  // The default limit is 1 MiB, checked before anything is parsed.
  const std::string big = "\"" + std::string((1 << 20) - 1, 'a') + "\"";
  EXPECT_EQ(JsonError(big), "JSON: body of 1048577 bytes exceeds the limit of 1048576");
  const std::string at_limit = "\"" + std::string((1 << 20) - 2, 'a') + "\"";
  EXPECT_EQ(ParseJson(at_limit).AsString("s").size(), size_t((1 << 20) - 2));
}

TEST(JsonValue, DepthLimitCountsArraysObjectsAndValues) {
  JsonLimits l;
  l.max_depth = 2;
  EXPECT_NO_THROW(ParseJson("[[1]]", l));               // the 1 is at depth 2
  EXPECT_NO_THROW(ParseJson(R"({"a": {"b": 1}})", l));  // so is this 1
  EXPECT_NO_THROW(ParseJson("[[[]]]", l));  // an empty array at depth 2 holds nothing deeper
  EXPECT_EQ(JsonError("[[[1]]]", l), "JSON: nesting deeper than 2");
  EXPECT_EQ(JsonError("[[[[]]]]", l), "JSON: nesting deeper than 2");
  EXPECT_EQ(JsonError(R"({"a": {"b": [1]}})", l), "JSON: nesting deeper than 2");
  EXPECT_EQ(JsonError(R"([[1, 2, "x"]])", l), "");
  // 100000 brackets: refused at depth 17, no stack overflow.
  EXPECT_EQ(JsonError(std::string(100000, '[')), "JSON: nesting deeper than 16");
  EXPECT_EQ(JsonError(std::string(100000, '{')),
            "JSON at byte 2: syntax error while parsing object key - unexpected '{'; expected "
            "string literal");
}

TEST(JsonValue, NumbersBeyondADoubleAreRefused) {
  for (const char* big : {"1e999", "-1e400", "[1, 2e308]"}) {
    const std::string m = JsonError(big);
    EXPECT_NE(m.find("out of range"), std::string::npos) << big << ": " << m;
  }
  EXPECT_EQ(ParseJson("1.7976931348623157e308").AsNumber("n"), 1.7976931348623157e308);
  EXPECT_EQ(ParseJson("1e-400").AsNumber("n"), 0.0);  // underflow is zero, as strtod gives
  EXPECT_EQ(ParseJson("-0").AsNumber("n"), 0.0);
  // Integers beyond 64 bits are doubles; as an integer they are out of the asked range.
  const JsonValue huge = ParseJson("123456789012345678901234567890");
  EXPECT_EQ(huge.AsNumber("n"), 123456789012345678901234567890.0);
  try {
    huge.AsInt("width", 16, 4096);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "width: 1.2345678901234568e+29 is not an integer in [16, 4096]");
  }
  EXPECT_EQ(ParseJson("18446744073709551615").AsNumber("n"), 18446744073709551615.0);
  EXPECT_EQ(ParseJson("-9223372036854775808").AsInt("n", -9223372036854775807LL - 1, 0),
            -9223372036854775807LL - 1);
}

TEST(JsonValue, ErrorsSayWhereAndWhat) {
  EXPECT_EQ(JsonError("[1,]"),
            "JSON at byte 4: syntax error while parsing value - unexpected ']'; expected '[', "
            "'{', or a literal");
  EXPECT_EQ(JsonError(R"({"a":1,"a":2})"), "JSON: duplicate key \"a\"");
  EXPECT_EQ(JsonError(R"({"x": {"a":1}, "a": 2})"), "");  // the same key in another object
  EXPECT_NE(JsonError("\"\xc3\"").find("JSON at byte"), std::string::npos);
  EXPECT_NE(JsonError("").find("unexpected end of input"), std::string::npos);
  const JsonValue v = ParseJson(R"({"n": [1, {"k": null}]})");
  // The byte is counted from 1: where the parser stopped (here the end, after 7 bytes).
  EXPECT_EQ(
      JsonError("{\"n\": 1"),
      "JSON at byte 8: syntax error while parsing object - unexpected end of input; expected '}'");
  try {
    v.Find("n")->AsObject("command.n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "command.n: expected an object, got an array");
  }
  EXPECT_TRUE(v.Find("n")->AsArray("n")[1].Find("k")->is_null());
  EXPECT_FALSE(v.Find("missing").has_value());
}

TEST(JsonValue, QuoteWritesValidJson) {
  EXPECT_EQ(JsonQuote("tab\there\nnl \x7f"), "\"tab\\there\\nnl \x7f\"");
  EXPECT_EQ(JsonQuote("caf\xc3\xa9"), "\"caf\xc3\xa9\"");
  EXPECT_EQ(JsonQuote("bad \xff byte"), "\"bad \xef\xbf\xbd byte\"");  // U+FFFD
  EXPECT_EQ(ParseJson(JsonQuote("\x01\x1f\"\\")).AsString("s"), "\x01\x1f\"\\");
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
  for (const char* bad :
       {"{}", "[1]", "[{}]", R"([{"t":"fly"}])", R"([{"t":"move","x":1}])",
        R"([{"t":"move","x":"1","y":2}])", R"([{"t":"move","x":1e6,"y":2}])",
        R"([{"t":"button","button":3,"down":true}])", R"([{"t":"button","button":0}])",
        R"([{"t":"key","code":"KeyW","down":1}])",
        R"([{"t":"key","code":"KeyW","down":true,"mods":16}])",
        R"([{"t":"resize","width":8,"height":100}])",
        R"([{"t":"resize","width":100.5,"height":100}])", R"([{"t":"wheel","dx":0,"dy":500}])",
        R"([[[[1]]]])"}) {
    EXPECT_THROW(ParseInputBatch(bad), InputError) << bad;
  }
  InputLimits l;
  l.max_events = 2;
  EXPECT_THROW(
      ParseInputBatch(
          R"([{"t":"move","x":1,"y":1},{"t":"move","x":1,"y":1},{"t":"move","x":1,"y":1}])", l),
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

TEST(FrameHub, DeltasNeedTheirWholeFrame) {
  FrameHub hub;
  EXPECT_FALSE(hub.PublishDelta(4, 3, "d", {{0, 0, 4, 3, 0, 0}}));  // no whole frame yet
  hub.Publish(4, 3, "whole");
  ASSERT_TRUE(hub.PublishDelta(4, 3, "d1", {{0, 0, 4, 3, 0, 0}}));
  ASSERT_TRUE(hub.PublishDelta(4, 3, "d2", {{0, 0, 2, 2, 0, 0}}));
  auto f = hub.WaitNewer(0, std::chrono::milliseconds(1));  // a slow viewer gets the newest delta
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->sequence, 3u);
  EXPECT_FALSE(f->whole());
  EXPECT_EQ(f->key(), 1u);
  ASSERT_NE(f->base, nullptr);
  EXPECT_EQ(f->base->jpeg, "whole");
  EXPECT_EQ(f->rects, (std::vector<DeltaRect>{{0, 0, 2, 2, 0, 0}}));
  EXPECT_FALSE(
      hub.PublishDelta(5, 3, "d", {{0, 0, 5, 3, 0, 0}}));  // another size needs a whole frame
  hub.Publish(5, 3, "whole 2");
  EXPECT_TRUE(hub.Latest()->whole());
  EXPECT_EQ(hub.Latest()->key(), 4u);
}

TEST(FrameHub, WholeViewerAsksForAWholeFrame) {
  FrameHub hub;
  int requests = 0;
  hub.SetWholeRequest([&] { ++requests; });
  hub.AddWholeViewer();
  EXPECT_EQ(requests, 1);
  EXPECT_EQ(hub.whole_viewers(), 1);
  hub.RemoveWholeViewer();
  EXPECT_EQ(hub.whole_viewers(), 0);
  hub.SetWholeRequest(nullptr);
  hub.AddWholeViewer();
  EXPECT_EQ(requests, 1);
}

gui::RgbaImage Frame(int w, int h) {
  gui::RgbaImage f;
  f.width = w, f.height = h;
  f.pixels.resize(size_t(w) * h * 4);
  for (size_t i = 0; i < f.pixels.size(); ++i) f.pixels[i] = uint8_t(i * 7 % 251);
  return f;
}
void Touch(gui::RgbaImage* f, int x, int y) {
  f->pixels[(size_t(y) * f->width + x) * 4 + 1] ^= 0x55;
}

TEST(FrameDelta, ChangedTilesAndTheirArea) {
  // 40 x 20: 3 x 2 tiles, the right column 8 px wide, the bottom row 4 px high.
  const gui::RgbaImage a = Frame(40, 20);
  gui::RgbaImage b = a;
  TileMap map;
  EXPECT_FALSE(MarkChangedTiles(a, b, &map));
  EXPECT_EQ(map.cols, 3);
  EXPECT_EQ(map.rows, 2);
  EXPECT_FALSE(map.Any());
  Touch(&b, 0, 0);
  Touch(&b, 39, 19);
  EXPECT_TRUE(MarkChangedTiles(a, b, &map));
  EXPECT_EQ(map.dirty, (std::vector<uint8_t>{1, 0, 0, 0, 0, 1}));
  EXPECT_DOUBLE_EQ(map.AreaFraction(), (16.0 * 16 + 8 * 4) / (40 * 20));  // 0.36
  int atlas_height = 0;
  const auto rects = PackDirtyTiles(map, &atlas_height);
  // The edge tile is clipped to the frame but keeps a 16 px place in the atlas (48 wide).
  EXPECT_EQ(rects, (std::vector<DeltaRect>{{0, 0, 16, 16, 0, 0}, {32, 16, 8, 4, 16, 0}}));
  EXPECT_EQ(atlas_height, 16);
  // Marks accumulate: a later frame that changes back adds nothing and removes nothing.
  EXPECT_TRUE(MarkChangedTiles(b, a, &map));
  EXPECT_EQ(map.dirty, (std::vector<uint8_t>{1, 0, 0, 0, 0, 1}));
}

TEST(FrameDelta, RunsMergeDownAndPackInShelves) {
  // 64 x 48 (4 x 3 tiles), dirty: a 2 x 2 block at the top left, tile (3, 0) and tile (3, 2).
  const gui::RgbaImage a = Frame(64, 48);
  gui::RgbaImage b = a;
  for (auto [tx, ty] : {std::pair{0, 0}, {1, 0}, {0, 1}, {1, 1}, {3, 0}, {3, 2}})
    Touch(&b, tx * 16 + 5, ty * 16 + 9);
  TileMap map;
  ASSERT_TRUE(MarkChangedTiles(a, b, &map));
  int atlas_height = 0;
  const auto rects = PackDirtyTiles(map, &atlas_height);
  // Row 0: runs [0, 2) and [3, 4); row 1 continues [0, 2) only; row 2 starts [3, 4) anew.
  // Atlas 64 wide: 32 + 16 + 16 fit on one 32 px shelf.
  EXPECT_EQ(rects, (std::vector<DeltaRect>{
                       {0, 0, 32, 32, 0, 0}, {48, 0, 16, 16, 32, 0}, {48, 32, 16, 16, 48, 0}}));
  EXPECT_EQ(atlas_height, 32);
  const gui::RgbaImage atlas = BuildAtlas(b, rects, atlas_height);
  ASSERT_EQ(atlas.width, 64);
  ASSERT_EQ(atlas.height, 32);
  for (const DeltaRect& r : rects)
    for (int y = 0; y < r.h; ++y)
      for (int x = 0; x < r.w; ++x)
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(atlas.at(r.ax + x, r.ay + y)[c], b.at(r.x + x, r.y + y)[c]);
  EXPECT_EQ(atlas.at(48, 16)[1], 0);  // below the last piece: black
}

TEST(FrameDelta, AFullShelfStartsTheNext) {
  // 48 x 32 (3 x 2 tiles): tiles (0, 0), (2, 0) and the whole bottom row.
  const gui::RgbaImage a = Frame(48, 32);
  gui::RgbaImage b = a;
  for (auto [tx, ty] : {std::pair{0, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}})
    Touch(&b, tx * 16, ty * 16);
  TileMap map;
  ASSERT_TRUE(MarkChangedTiles(a, b, &map));
  int atlas_height = 0;
  const auto rects = PackDirtyTiles(map, &atlas_height);
  // 16 + 16 on the first shelf; the 48 px bottom run does not fit beside them.
  EXPECT_EQ(rects, (std::vector<DeltaRect>{
                       {0, 0, 16, 16, 0, 0}, {32, 0, 16, 16, 16, 0}, {0, 16, 48, 16, 0, 16}}));
  EXPECT_EQ(atlas_height, 32);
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
  EXPECT_EQ(Xs(s.Accept("q", 1, Moves({7}), t)),
            (std::vector<double>{7}));  // pages are independent
}

TEST(InputSequencer, SkipsAGapThatStaysOpen) {
  InputSequencer s(std::chrono::milliseconds(500), 16);
  const auto t = InputSequencer::Clock::now();
  EXPECT_TRUE(s.Accept("p", 2, Moves({2}), t).empty());
  // 1 never comes; 600 ms later the next batch releases both in order.
  EXPECT_EQ(Xs(s.Accept("p", 3, Moves({3}), t + std::chrono::milliseconds(600))),
            (std::vector<double>{2, 3}));
  EXPECT_TRUE(
      s.Accept("p", 1, Moves({1}), t + std::chrono::milliseconds(700)).empty());  // too late
}

}  // namespace
}  // namespace ceilsim::web
