#include "ceilsim/sweep/sweep_spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ceilsim/core/error.h"
#include "ceilsim/sim/scenario.h"

namespace ceilsim::sweep {
namespace {

namespace fs = std::filesystem;

std::string Flow(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

YAML::Node LoadText(const std::string& text, const std::string& where) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where + ":" + std::to_string(e.mark.line + 1) + ": YAML error: " + e.msg);
  }
}

// An absolute, normalized path for `p` relative to `dir` ("default" stays).
std::string Resolve(const std::string& p, const fs::path& dir) {
  if (p == "default") return p;
  const fs::path q(p);
  return fs::absolute(q.is_relative() ? dir / q : q).lexically_normal().string();
}

std::vector<std::string> Values(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() == 0)
    throw InputError(where + ": expected a non-empty list of values, got '" + Flow(n) + "'");
  std::vector<std::string> v;
  for (const YAML::Node& x : n) v.push_back(Flow(x));
  return v;
}

void CheckKey(const std::string& key, const std::string& where, std::set<std::string>* seen) {
  if (key == "seed" || key == "world")
    throw InputError(where + ": '" + key + "' is set by the spec's " + key + "s: list");
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
    throw InputError(where + ": '" + key + "' is not a dotted scenario key");
  if (!seen->insert(key).second) throw InputError(where + ": key '" + key + "' is varied twice");
}

SweepAxis ZipGroup(const YAML::Node& g, const std::string& where, std::set<std::string>* seen) {
  if (!g.IsMap() || g.size() == 0)
    throw InputError(where + ": expected a mapping of keys to lists of equal length");
  SweepAxis axis;
  std::vector<std::vector<std::string>> columns;
  for (const auto& kv : g) {
    const std::string key = kv.first.as<std::string>();
    CheckKey(key, where, seen);
    columns.push_back(Values(kv.second, where + "." + key));
    if (columns.back().size() != columns.front().size())
      throw InputError(where + ": '" + key + "' has " + std::to_string(columns.back().size()) +
                       " values, '" + axis.keys.front() + "' has " +
                       std::to_string(columns.front().size()) + " (zip pairs them one to one)");
    axis.keys.push_back(key);
  }
  for (size_t r = 0; r < columns.front().size(); ++r) {
    std::vector<std::string> row;
    for (const auto& c : columns) row.push_back(c[r]);
    axis.rows.push_back(row);
  }
  return axis;
}

// Sets the dotted key in `root` (a mapping).
void SetDotted(YAML::Node root, const std::string& key, const YAML::Node& value,
               const std::string& where) {
  YAML::Node node = root;
  std::string done;
  size_t pos = 0;
  for (;;) {
    const size_t dot = key.find('.', pos);
    const std::string part = key.substr(pos, dot == std::string::npos ? dot : dot - pos);
    if (dot == std::string::npos) {
      node[part] = value;
      return;
    }
    if (!done.empty()) done += '.';
    done += part;
    const YAML::Node child = node[part];
    if (child.IsScalar() && done == "noise") {  // a preset name: keep it, set stages beside it
      YAML::Node m(YAML::NodeType::Map);
      m["preset"] = child.as<std::string>();
      node[part] = m;
    } else if (!child.IsDefined() || child.IsNull()) {
      node[part] = YAML::Node(YAML::NodeType::Map);
    } else if (!child.IsMap()) {
      throw InputError(where + ": cannot set '" + key + "': '" + done + "' is '" + Flow(child) +
                       "', not a mapping");
    }
    const YAML::Node next = node[part];
    node.reset(next);
    pos = dot + 1;
  }
}

}  // namespace

std::vector<std::string> SweepSpec::Keys() const {
  std::vector<std::string> k;
  for (const SweepAxis& a : axes) k.insert(k.end(), a.keys.begin(), a.keys.end());
  return k;
}

SweepSpec ParseSpecYaml(const std::string& text, const std::string& path);

SweepSpec ParseSweepSpec(const std::string& text, const std::string& path) {
  try {
    return ParseSpecYaml(text, path);
  } catch (const YAML::Exception& e) {  // a list where a name belongs, and the like
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

SweepSpec ParseSpecYaml(const std::string& text, const std::string& path) {
  SweepSpec s;
  s.path = path;
  const fs::path dir = fs::absolute(path).parent_path();
  const YAML::Node root = LoadText(text, path);
  if (!root.IsMap()) throw InputError(path + ": expected a mapping (verb, base, seeds, grid, ...)");
  static const std::set<std::string> known = {"verb", "base", "worlds", "seeds",
                                              "args", "grid", "zip"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k))
      throw InputError(path + ": unknown key '" + k +
                       "' (known: verb, base, worlds, seeds, args, grid, zip)");
  }
  if (!root["verb"])
    throw InputError(path + ": 'verb' is missing (run, explore, relocalize-bench)");
  s.verb = root["verb"].as<std::string>("");
  if (s.verb != "run" && s.verb != "explore" && s.verb != "relocalize-bench")
    throw InputError(path + ".verb = '" + Flow(root["verb"]) +
                     "' is not run, explore or relocalize-bench");
  if (root["base"]) {
    if (!root["base"].IsScalar()) throw InputError(path + ".base: expected a scenario file path");
    s.base_path = Resolve(root["base"].as<std::string>(), dir);
    std::ifstream in(s.base_path);
    if (!in) throw InputError(path + ".base: cannot read '" + s.base_path + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    s.base_yaml = ss.str();
  }
  if (const YAML::Node w = root["worlds"]) {
    const std::vector<std::string> v = Values(w, path + ".worlds");
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string where = path + ".worlds[" + std::to_string(i) + "]";
      if (!w[i].IsScalar()) throw InputError(where + ": expected 'default' or a world file");
      const std::string world = Resolve(w[i].as<std::string>(), dir);
      if (world != "default" && !fs::is_regular_file(world))
        throw InputError(where + ": world file '" + world + "' does not exist");
      if (std::count(s.worlds.begin(), s.worlds.end(), world))
        throw InputError(where + ": '" + world + "' is listed twice");
      s.worlds.push_back(world);
    }
  }
  if (const YAML::Node n = root["seeds"]) {
    Values(n, path + ".seeds");
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string where = path + ".seeds[" + std::to_string(i) + "]";
      long long v = -1;
      try {
        v = n[i].as<long long>();
      } catch (const YAML::Exception&) {
        throw InputError(where + " = '" + Flow(n[i]) + "' is not an integer");
      }
      if (v < 0) throw InputError(where + " = " + std::to_string(v) + " must be >= 0");
      if (std::count(s.seeds.begin(), s.seeds.end(), uint64_t(v)))
        throw InputError(where + " = " + std::to_string(v) + " is listed twice");
      s.seeds.push_back(uint64_t(v));
    }
  }
  if (const YAML::Node a = root["args"]) {
    if (!a.IsSequence()) throw InputError(path + ".args: expected a list of arguments");
    for (const YAML::Node& x : a) {
      const std::string arg = x.as<std::string>();
      for (const char* own : {"--scenario", "--out", "--world", "--seed", "--camera"})
        if (arg == own || arg.rfind(std::string(own) + "=", 0) == 0)
          throw InputError(path + ".args: '" + arg +
                           "' is set by the sweep (scenario keys, worlds:, seeds:)");
      s.args.push_back(arg);
    }
  }
  std::set<std::string> seen;
  if (const YAML::Node g = root["grid"]) {
    if (!g.IsMap()) throw InputError(path + ".grid: expected a mapping of keys to lists");
    for (const auto& kv : g) {
      const std::string key = kv.first.as<std::string>();
      CheckKey(key, path + ".grid", &seen);
      SweepAxis axis;
      axis.keys = {key};
      for (const std::string& v : Values(kv.second, path + ".grid." + key))
        axis.rows.push_back({v});
      s.axes.push_back(axis);
    }
  }
  if (const YAML::Node z = root["zip"]) {
    if (z.IsSequence()) {
      for (size_t i = 0; i < z.size(); ++i)
        s.axes.push_back(ZipGroup(z[i], path + ".zip[" + std::to_string(i) + "]", &seen));
    } else {
      s.axes.push_back(ZipGroup(z, path + ".zip", &seen));
    }
  }
  return s;
}

SweepSpec LoadSweepSpec(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open sweep spec");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseSweepSpec(ss.str(), path);
}

std::string SetDottedKey(const std::string& yaml, const std::string& key,
                         const std::string& value_yaml, const std::string& where) {
  YAML::Node root = LoadText(yaml, where);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(where + ": expected a mapping");
  SetDotted(root, key, LoadText(value_yaml, where + "." + key), where);
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

std::vector<SweepRun> ExpandRuns(const SweepSpec& spec) {
  const std::string base_where = spec.base_path.empty() ? spec.path + ".base" : spec.base_path;
  YAML::Node base = LoadText(spec.base_yaml, base_where);
  if (base.IsNull()) base = YAML::Node(YAML::NodeType::Map);
  if (!base.IsMap()) throw InputError(base_where + ": expected a scenario mapping");
  // The base's own world, absolute, so that a run's scenario reads the same world from its folder.
  std::string base_world = "default";
  if (base["world"]) {
    const fs::path dir =
        fs::absolute(spec.base_path.empty() ? spec.path : spec.base_path).parent_path();
    base_world = Resolve(base["world"].as<std::string>(""), dir);
    base["world"] = base_world;
  }
  long long base_seed = 1;
  if (base["seed"]) {
    try {
      base_seed = base["seed"].as<long long>();
    } catch (const YAML::Exception&) {
      throw InputError(base_where + ".seed = '" + Flow(base["seed"]) + "' is not an integer");
    }
  }
  const std::vector<std::string> worlds =
      spec.worlds.empty() ? std::vector<std::string>{base_world} : spec.worlds;
  const std::vector<uint64_t> seeds =
      spec.seeds.empty() ? std::vector<uint64_t>{uint64_t(std::max(0LL, base_seed))} : spec.seeds;
  size_t combos = 1;
  for (const SweepAxis& a : spec.axes) combos *= a.rows.size();

  std::vector<SweepRun> runs;
  for (const std::string& world : worlds)
    for (size_t c = 0; c < combos; ++c)
      for (uint64_t seed : seeds) {
        SweepRun r;
        r.index = int(runs.size());
        char id[16];
        std::snprintf(id, sizeof id, "%04d", r.index);
        r.id = id;
        r.world = world;
        r.seed = seed;
        YAML::Node node = YAML::Clone(base);
        // explore takes the world as --world: a world other than the base's own then gets
        // the explorer's start, not the base's (app/cli/explore.cpp).
        node["world"] = spec.verb == "explore" ? base_world : world;
        node["seed"] = seed;
        size_t rest = c;
        std::vector<size_t> point(spec.axes.size());
        for (size_t a = spec.axes.size(); a-- > 0;) {
          point[a] = rest % spec.axes[a].rows.size();
          rest /= spec.axes[a].rows.size();
        }
        std::string label = "world " + world + ", seed " + std::to_string(seed);
        for (size_t a = 0; a < spec.axes.size(); ++a)
          for (size_t k = 0; k < spec.axes[a].keys.size(); ++k) {
            r.values.emplace_back(spec.axes[a].keys[k], spec.axes[a].rows[point[a]][k]);
            label += ", " + spec.axes[a].keys[k] + " = " + spec.axes[a].rows[point[a]][k];
          }
        const std::string where = spec.path + ": run " + r.id + " (" + label + ")";
        for (const auto& [key, value] : r.values)
          SetDotted(node, key, LoadText(value, where + "." + key), where);
        YAML::Emitter e;
        e << node;
        r.scenario_yaml = std::string(e.c_str()) + "\n";
        Scenario parsed;
        try {
          parsed = ParseScenario(r.scenario_yaml, "scenario");
        } catch (const InputError& err) {
          throw InputError(where + ": " + err.what());
        }
        if (spec.verb == "run" && parsed.tour && parsed.world != "default")
          throw InputError(where +
                           ": trajectory 'tour' is the default world's tour; give the "
                           "base a 'trajectory' list of motions for world " +
                           parsed.world);
        r.command = {spec.verb, "--scenario", "scenario.yaml", "--out", "out"};
        if (spec.verb == "explore") {
          r.command.insert(r.command.end(), {"--world", world, "--camera",
                                             std::to_string(parsed.camera.intrinsics.width) + "x" +
                                                 std::to_string(parsed.camera.intrinsics.height)});
        }
        r.command.insert(r.command.end(), spec.args.begin(), spec.args.end());
        runs.push_back(std::move(r));
      }
  return runs;
}

std::string SweepBaseSpec(const std::string& scenario_file, uint64_t seed, const std::string& key,
                          const std::string& value_yaml) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "verb" << YAML::Value << "run" << YAML::Key << "base"
    << YAML::Value << scenario_file << YAML::Key << "seeds" << YAML::Value << YAML::Flow
    << YAML::BeginSeq << seed << YAML::EndSeq << YAML::Key << "grid" << YAML::Value
    << YAML::BeginMap << YAML::Key << key << YAML::Value << YAML::Flow
    << LoadText("[" + value_yaml + "]", key) << YAML::EndMap << YAML::EndMap;
  return std::string(
             "# A sweep over the saved scenario (docs/sweeps.md): add values, keys, seeds, then\n"
             "#   ceilsim sweep --spec THIS_FILE --out DIR\n") +
         e.c_str() + "\n";
}

}  // namespace ceilsim::sweep
