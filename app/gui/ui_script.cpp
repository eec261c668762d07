#include "gui/ui_script.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"

namespace ceilsim::gui {

namespace {

// Splits a line into words; "double quotes" group words (widget names with spaces).
std::vector<std::string> Words(const std::string& line, const std::string& where) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false, any = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
      any = true;
    } else if (!quoted && (c == ' ' || c == '\t')) {
      if (any) out.push_back(cur);
      cur.clear();
      any = false;
    } else if (!quoted && c == '#') {
      break;
    } else {
      cur += c;
      any = true;
    }
  }
  if (quoted) throw InputError(where + ": unmatched '\"'");
  if (any) out.push_back(cur);
  return out;
}

double Number(const std::string& s, const std::string& where) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used != s.size() || s.empty()) throw InputError(where + ": '" + s + "' is not a number");
  return v;
}

// verb -> (min args, max args); -1 = any number.
const std::map<std::string, std::pair<int, int>>& Verbs() {
  static const std::map<std::string, std::pair<int, int>> v = {
      {"wait", {1, 1}},   {"drive", {1, 1}},       {"turn", {1, 1}},     {"pitch", {1, 1}},
      {"height", {1, 1}}, {"measure", {0, 0}},     {"step", {0, 1}},     {"play", {0, 0}},
      {"pause", {0, 0}},  {"key", {1, 2}},         {"click", {1, 3}},    {"drag", {3, 3}},
      {"type", {1, -1}},  {"set", {2, 2}},         {"load_world", {1, 1}}, {"mouse", {2, 2}},
      {"press", {0, 1}},  {"release", {0, 1}},     {"wheel", {1, 1}},    {"view3d", {3, 6}},
      {"kidnap", {2, 3}}, {"goal", {2, 2}},        {"reset", {1, 1}},    {"quit", {0, 0}},
      {"color3d", {1, 1}}, {"inject", {3, 3}}, {"explore", {1, 1}}, {"lost", {0, 0}}};
  return v;
}

// "W", "ctrl+A", "shift+Tab": a key and its modifiers; key -1 when unknown.
std::pair<int, int> KeyCombo(const std::string& text) {
  int mods = 0;
  std::string rest = text;
  for (;;) {
    const size_t plus = rest.find('+');
    if (plus == std::string::npos || plus + 1 >= rest.size()) break;
    std::string m = rest.substr(0, plus);
    for (char& c : m) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (m == "ctrl" || m == "control") mods |= mod::kControl;
    else if (m == "shift") mods |= mod::kShift;
    else if (m == "alt") mods |= mod::kAlt;
    else if (m == "super") mods |= mod::kSuper;
    else return {-1, 0};
    rest = rest.substr(plus + 1);
  }
  return {key::FromName(rest), mods};
}

}  // namespace

Script ParseScript(const std::string& text, const std::string& name) {
  Script s;
  s.source = name;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string where = name + ":" + std::to_string(n);
    std::vector<std::string> w = Words(line, where);
    if (w.empty()) continue;
    auto it = Verbs().find(w[0]);
    if (it == Verbs().end()) throw InputError(where + ": unknown action '" + w[0] + "' (see docs/gui.md)");
    const int args = int(w.size()) - 1;
    if (args < it->second.first || (it->second.second >= 0 && args > it->second.second))
      throw InputError(where + ": '" + w[0] + "' takes " + std::to_string(it->second.first) +
                       (it->second.second != it->second.first ? " or more" : "") + " argument(s), got " +
                       std::to_string(args));
    ScriptAction a{w[0], std::vector<std::string>(w.begin() + 1, w.end()), n};
    // Check numbers now so a typo fails before the window opens.
    static const std::map<std::string, int> numeric_from = {
        {"wait", 0}, {"drive", 0}, {"turn", 0}, {"pitch", 0}, {"height", 0}, {"step", 0},
        {"mouse", 0}, {"wheel", 0}, {"view3d", 0}, {"kidnap", 0}, {"goal", 0}, {"inject", 0},
        {"drag", 1}, {"click", 1}, {"set", 1}, {"key", 1}};
    auto nf = numeric_from.find(a.verb);
    if (nf != numeric_from.end())
      for (size_t i = size_t(nf->second); i < a.args.size(); ++i) Number(a.args[i], where);
    if (a.verb == "key" && KeyCombo(a.args[0]).first < 0)
      throw InputError(where + ": unknown key '" + a.args[0] + "'");
    if (a.verb == "set" && FindParameter(a.args[0]) == nullptr)
      throw InputError(where + ": unknown parameter '" + a.args[0] + "'");
    if (a.verb == "reset" && a.args[0] != "map" && a.args[0] != "robot")
      throw InputError(where + ": reset takes 'map' or 'robot', got '" + a.args[0] + "'");
    if (a.verb == "explore" && a.args[0] != "on" && a.args[0] != "off") {
      double steps = 0;
      try {
        steps = Number(a.args[0], where);
      } catch (const InputError&) {
        steps = 0;
      }
      if (!(steps >= 1 && steps <= 1e6 && steps == std::floor(steps)))
        throw InputError(where + ": explore takes on, off or a number of steps >= 1, got '" +
                         a.args[0] + "'");
    }
    if (a.verb == "color3d" && a.args[0] != "height" && a.args[0] != "normal" && a.args[0] != "count")
      throw InputError(where + ": color3d takes height, normal or count, got '" + a.args[0] + "'");
    s.actions.push_back(std::move(a));
  }
  return s;
}

Script LoadScript(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot read script");
  std::stringstream ss;
  ss << f.rdbuf();
  return ParseScript(ss.str(), path);
}

bool ScriptRunner::Advance(UiApp& app, InputFeeder& feeder) {
  // Events held back (drag steps, key holds) go out one frame at a time.
  if (!delayed_.empty()) {
    if (delayed_frames_.front() > 0) {
      --delayed_frames_.front();
      return true;
    }
    feeder.Push(delayed_.front());
    delayed_.erase(delayed_.begin());
    delayed_frames_.erase(delayed_frames_.begin());
    return true;
  }
  if (wait_ > 0) {
    --wait_;
    return true;
  }
  if (!feeder.Idle() || app.Busy()) return true;
  if (next_ >= script_.actions.size()) return false;
  Start(script_.actions[next_++], app, feeder);
  return true;
}

void ScriptRunner::Start(const ScriptAction& a, UiApp& app, InputFeeder& feeder) {
  const std::string where = script_.source + ":" + std::to_string(a.line);
  const auto num = [&](size_t i) { return Number(a.args[i], where); };
  const auto widget = [&](const std::string& name) {
    auto r = app.FindWidget(name);
    if (!r) {
      std::string known;
      for (const auto& [k, v] : app.widgets) known += (known.empty() ? "" : ", ") + k;
      throw InputError(where + ": no widget '" + name + "' on screen (visible: " + known + ")");
    }
    return *r;
  };
  const std::string& v = a.verb;
  if (v == "wait") {
    wait_ = std::max(0, int(num(0)));
  } else if (v == "drive") {
    app.QueueMotion(Motion::Kind::kDrive, num(0));
  } else if (v == "turn") {
    app.QueueMotion(Motion::Kind::kTurn, Deg2Rad(num(0)));
  } else if (v == "pitch") {
    app.QueueMotion(Motion::Kind::kPitch, Deg2Rad(num(0)));
  } else if (v == "height") {
    app.QueueMotion(Motion::Kind::kHeight, num(0));
  } else if (v == "measure") {
    app.Measure();
  } else if (v == "step") {
    const int n = a.args.empty() ? 1 : int(num(0));
    for (int i = 0; i < n; ++i) app.StepTour();
  } else if (v == "play") {
    app.playing = true;
  } else if (v == "pause") {
    app.playing = false;
  } else if (v == "key") {
    const auto [k, mods] = KeyCombo(a.args[0]);
    const int hold = a.args.size() > 1 ? std::max(1, int(num(1))) : 1;
    feeder.Push(InputEvent::Key(k, true, mods));
    delayed_.push_back(InputEvent::Key(k, false));  // the key is down for `hold` frames
    delayed_frames_.push_back(hold - 1);
  } else if (v == "click") {
    const WidgetRect r = widget(a.args[0]);
    const float fx = a.args.size() > 1 ? float(num(1)) : 0.5f, fy = a.args.size() > 2 ? float(num(2)) : 0.5f;
    const ImVec2 p = r.At(fx, fy);
    feeder.Push(InputEvent::MouseMove(p.x, p.y));
    feeder.Push(InputEvent::MouseButton(0, true));
    feeder.Push(InputEvent::MouseButton(0, false));
  } else if (v == "drag") {
    const WidgetRect r = widget(a.args[0]);
    const ImVec2 p = r.At(0.5f, 0.5f);
    const double dx = num(1), dy = num(2);
    feeder.Push(InputEvent::MouseMove(p.x, p.y));
    feeder.Push(InputEvent::MouseButton(0, true));
    const int steps = 6;
    for (int i = 1; i <= steps; ++i) {
      delayed_.push_back(InputEvent::MouseMove(p.x + dx * i / steps, p.y + dy * i / steps));
      delayed_frames_.push_back(0);
    }
    delayed_.push_back(InputEvent::MouseButton(0, false));
    delayed_frames_.push_back(0);
  } else if (v == "type") {
    std::string text;
    for (size_t i = 0; i < a.args.size(); ++i) text += (i ? " " : "") + a.args[i];
    for (unsigned char c : text) feeder.Push(InputEvent::Text(c));
  } else if (v == "set") {
    if (!app.SetParameter(a.args[0], num(1))) throw InputError(where + ": " + app.status);
  } else if (v == "load_world") {
    app.world_path = a.args[0];
    app.LoadWorld(a.args[0]);
  } else if (v == "mouse") {
    feeder.Push(InputEvent::MouseMove(num(0), num(1)));
  } else if (v == "press" || v == "release") {
    feeder.Push(InputEvent::MouseButton(a.args.empty() ? 0 : int(num(0)), v == "press"));
  } else if (v == "wheel") {
    feeder.Push(InputEvent::Wheel(0, num(0)));
  } else if (v == "view3d") {
    app.orbit_fitted = true;
    app.orbit.yaw = float(Deg2Rad(num(0)));
    app.orbit.pitch = float(Deg2Rad(num(1)));
    app.orbit.distance = float(num(2));
    if (a.args.size() >= 6) app.orbit.target = Eigen::Vector3f(float(num(3)), float(num(4)), float(num(5)));
    ++app.view_version;
  } else if (v == "color3d") {
    app.style.color = a.args[0] == "height" ? ColorMode::kHeight : a.args[0] == "normal" ? ColorMode::kNormal : ColorMode::kCount;
    ++app.view_version;
  } else if (v == "kidnap") {
    app.Kidnap(num(0), num(1), a.args.size() > 2 ? Deg2Rad(num(2)) : app.sim->true_pose().yaw);
  } else if (v == "lost") {
    app.TellLost();
  } else if (v == "goal") {
    app.QueueGoal(num(0), num(1));
  } else if (v == "inject") {
    app.InjectOdometryError(num(0), num(1), Deg2Rad(num(2)));
  } else if (v == "reset") {
    if (a.args[0] == "map") app.ResetMap();
    else app.ResetRobot();
  } else if (v == "explore") {
    if (a.args[0] == "on" || a.args[0] == "off") app.SetExploring(a.args[0] == "on");
    else app.QueueExploreSteps(int(num(0)));
  } else if (v == "quit") {
    quit_ = true;
  }
}

}  // namespace ceilsim::gui
