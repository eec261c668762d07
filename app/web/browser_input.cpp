#include "web/browser_input.h"

#include <cmath>
#include <map>
#include <string>

#include "ceilsim/core/error.h"
#include "web/json_value.h"

namespace ceilsim::web {

int KeyFromBrowserCode(std::string_view code) {
  namespace k = gui::key;
  if (code.size() == 4 && code.substr(0, 3) == "Key" && code[3] >= 'A' && code[3] <= 'Z') return code[3];
  if (code.size() == 6 && code.substr(0, 5) == "Digit" && code[5] >= '0' && code[5] <= '9') return code[5];
  static const std::map<std::string_view, int> names = {
      {"Space", k::kSpace},          {"Quote", k::kApostrophe},     {"Comma", k::kComma},
      {"Minus", k::kMinus},          {"Period", k::kPeriod},        {"Slash", k::kSlash},
      {"Escape", k::kEscape},        {"Enter", k::kEnter},          {"Tab", k::kTab},
      {"Backspace", k::kBackspace},  {"Insert", k::kInsert},        {"Delete", k::kDelete},
      {"ArrowRight", k::kRight},     {"ArrowLeft", k::kLeft},       {"ArrowDown", k::kDown},
      {"ArrowUp", k::kUp},           {"PageUp", k::kPageUp},        {"PageDown", k::kPageDown},
      {"Home", k::kHome},            {"End", k::kEnd},              {"NumpadEnter", k::kKeypadEnter},
      {"ShiftLeft", k::kLeftShift},  {"ControlLeft", k::kLeftControl}, {"AltLeft", k::kLeftAlt},
      {"MetaLeft", k::kLeftSuper},   {"ShiftRight", k::kRightShift},
      {"ControlRight", k::kRightControl}, {"AltRight", k::kRightAlt}, {"MetaRight", k::kRightSuper}};
  auto it = names.find(code);
  return it == names.end() ? -1 : it->second;
}

namespace {

double Coordinate(const JsonValue& e, const char* key, const std::string& where) {
  const auto v = e.Find(key);
  if (!v) throw InputError(where + ": missing \"" + key + "\"");
  const double d = v->AsNumber(where + "." + key);
  if (std::fabs(d) > 1e5) throw InputError(where + "." + key + ": " + std::to_string(d) + " is out of range");
  return d;
}

int Mods(const JsonValue& e, const std::string& where) {
  const auto v = e.Find("mods");
  return v ? int(v->AsInt(where + ".mods", 0, 15)) : 0;
}

bool Down(const JsonValue& e, const std::string& where) {
  const auto v = e.Find("down");
  if (!v) throw InputError(where + ": missing \"down\"");
  return v->AsBool(where + ".down");
}

// Decodes UTF-8 (already validated by the JSON reader) into code points.
std::vector<uint32_t> CodePoints(const std::string& s) {
  std::vector<uint32_t> out;
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int n = b < 0x80 ? 0 : b < 0xE0 ? 1 : b < 0xF0 ? 2 : 3;
    uint32_t cp = n == 0 ? b : n == 1 ? (b & 0x1F) : n == 2 ? (b & 0x0F) : (b & 0x07);
    for (int k = 1; k <= n && i + size_t(k) < s.size(); ++k) cp = (cp << 6) | (s[i + size_t(k)] & 0x3F);
    out.push_back(cp);
    i += size_t(n) + 1;
  }
  return out;
}

}  // namespace

InputBatch ParseInputBatch(std::string_view body, const InputLimits& limits) {
  JsonLimits jl;
  jl.max_bytes = limits.max_bytes;
  jl.max_depth = 3;
  const JsonValue doc = ParseJson(body, jl);
  const auto& items = doc.AsArray("input batch");
  if (items.size() > limits.max_events)
    throw InputError("input batch: " + std::to_string(items.size()) + " events exceed the limit of " +
                     std::to_string(limits.max_events));
  InputBatch batch;
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string where = "event " + std::to_string(i);
    const JsonValue& e = items[i];
    e.AsObject(where);
    const auto t = e.Find("t");
    if (!t) throw InputError(where + ": missing \"t\" (the event type)");
    const std::string& type = t->AsString(where + ".t");
    if (type == "move") {
      batch.events.push_back(gui::InputEvent::MouseMove(Coordinate(e, "x", where), Coordinate(e, "y", where)));
    } else if (type == "button") {
      const auto b = e.Find("button");
      if (!b) throw InputError(where + ": missing \"button\"");
      const int button = int(b->AsInt(where + ".button", 0, 2));
      batch.events.push_back(gui::InputEvent::MouseButton(button, Down(e, where), Mods(e, where)));
    } else if (type == "wheel") {
      const double dx = Coordinate(e, "dx", where), dy = Coordinate(e, "dy", where);
      if (std::fabs(dx) > 100 || std::fabs(dy) > 100) throw InputError(where + ": wheel step beyond +-100");
      batch.events.push_back(gui::InputEvent::Wheel(dx, dy));
    } else if (type == "key") {
      const auto c = e.Find("code");
      if (!c) throw InputError(where + ": missing \"code\"");
      const std::string& code = c->AsString(where + ".code");
      if (code.size() > 32) throw InputError(where + ".code: longer than 32 characters");
      const bool down = Down(e, where);
      const int mods = Mods(e, where);
      const int key = KeyFromBrowserCode(code);
      if (key < 0) ++batch.unknown_keys;
      else batch.events.push_back(gui::InputEvent::Key(key, down, mods));
    } else if (type == "text") {
      const auto s = e.Find("text");
      if (!s) throw InputError(where + ": missing \"text\"");
      const std::vector<uint32_t> cps = CodePoints(s->AsString(where + ".text"));
      if (cps.size() > limits.max_text)
        throw InputError(where + ".text: more than " + std::to_string(limits.max_text) + " characters");
      for (uint32_t cp : cps)
        if (cp >= 0x20 && cp != 0x7F) batch.events.push_back(gui::InputEvent::Text(cp));
    } else if (type == "resize") {
      const auto w = e.Find("width");
      const auto h = e.Find("height");
      if (!w || !h) throw InputError(where + ": resize needs \"width\" and \"height\"");
      batch.events.push_back(gui::InputEvent::Resize(
          int(w->AsInt(where + ".width", limits.min_size, limits.max_size)),
          int(h->AsInt(where + ".height", limits.min_size, limits.max_size))));
    } else {
      throw InputError(where + ".t: unknown event type \"" + type + "\"");
    }
  }
  return batch;
}

}  // namespace ceilsim::web
