#include "ceilsim/sweep/sweep_results.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "ceilsim/core/error.h"
#include "ceilsim/sweep/atomic_file.h"

namespace ceilsim::sweep {
namespace {

using Json = nlohmann::ordered_json;

const char* StateName(RunState s) {
  switch (s) {
    case RunState::kDone:
      return "done";
    case RunState::kFailed:
      return "failed";
    case RunState::kPending:
      return "pending";
  }
  return "?";
}

std::string Cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();  // numbers: shortest round-trip; booleans: true / false
}

// A setting: the world and the varied values (everything but the seed).
std::string SettingKey(const SweepRun& r) {
  std::string k = r.world;
  for (const auto& [key, v] : r.values) k += '\x1f' + v;
  return k;
}

bool ParseDouble(const std::string& s, double* v) {
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, *v);
  return ec == std::errc() && p == end && std::isfinite(*v);
}

}  // namespace

std::string FormatNumber(double v) {
  if (std::isnan(v)) return "";
  char buf[64];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : "";
}

std::vector<RunResult> ReadResults(const std::string& dir, const SweepPlan& plan) {
  std::vector<RunResult> out;
  for (const SweepRun& run : plan.runs) {
    RunResult r;
    r.run = run;
    r.state = StateOf(dir, run);
    const std::string d = RunDir(dir, run);
    std::string text;
    try {
      if (r.state == RunState::kDone && ReadWholeFile(d + "/metrics.json", &text)) {
        r.metrics = Json::parse(text);
        if (!r.metrics.is_object()) throw InputError(d + "/metrics.json: not a JSON object");
      } else if (r.state == RunState::kFailed && ReadWholeFile(d + "/failed.json", &text)) {
        const Json f = Json::parse(text);
        r.exit_code = f.at("exit_code").get<int>();
        r.message = f.at("message").get<std::string>();
      }
    } catch (const Json::exception& e) {
      throw InputError(d + ": " + (r.state == RunState::kDone ? "metrics.json" : "failed.json") +
                       " does not parse (" + e.what() + ")");
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string ToCsv(const Table& t) {
  const auto field = [](const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  const auto line = [&](const std::vector<std::string>& row) {
    std::string l;
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) l += ',';
      l += field(row[i]);
    }
    return l + "\n";
  };
  std::string s = line(t.header);
  for (const auto& r : t.rows) s += line(r);
  return s;
}

std::vector<std::string> MetricNames(const SweepPlan& plan, const std::vector<RunResult>& rs) {
  std::set<std::string> taken = {"run", "world", "seed", "status", "exit_code"};
  taken.insert(plan.keys.begin(), plan.keys.end());
  std::vector<std::string> names;
  for (const RunResult& r : rs)
    for (const auto& item : r.metrics.items())
      if (taken.insert(item.key()).second) names.push_back(item.key());
  return names;
}

Table ResultsTable(const SweepPlan& plan, const std::vector<RunResult>& results) {
  Table t;
  const std::vector<std::string> metrics = MetricNames(plan, results);
  t.header = {"run", "world", "seed"};
  t.header.insert(t.header.end(), plan.keys.begin(), plan.keys.end());
  t.header.insert(t.header.end(), {"status", "exit_code"});
  t.header.insert(t.header.end(), metrics.begin(), metrics.end());
  for (const RunResult& r : results) {
    std::vector<std::string> row = {r.run.id, r.run.world, std::to_string(r.run.seed)};
    for (const auto& [k, v] : r.run.values) row.push_back(v);
    row.push_back(StateName(r.state));
    row.push_back(r.state == RunState::kFailed ? std::to_string(r.exit_code) : "");
    for (const std::string& m : metrics)
      row.push_back(r.metrics.contains(m) ? Cell(r.metrics[m]) : "");
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::vector<SummaryRow> Summarize(const SweepPlan& plan, const std::vector<RunResult>& results) {
  const std::vector<std::string> metrics = MetricNames(plan, results);
  std::vector<std::string> order;  // settings in plan order
  std::map<std::string, std::vector<const RunResult*>> by_setting;
  for (const RunResult& r : results) {
    const std::string k = SettingKey(r.run);
    if (!by_setting.count(k)) order.push_back(k);
    by_setting[k];
    if (r.state == RunState::kDone) by_setting[k].push_back(&r);
  }
  std::map<std::string, const SweepRun*> first;
  for (const RunResult& r : results) first.emplace(SettingKey(r.run), &r.run);
  // Numeric metrics: a number (or null, a number the run could not compute) in any done run.
  std::vector<std::string> numeric;
  for (const std::string& m : metrics)
    for (const RunResult& r : results)
      if (r.state == RunState::kDone && r.metrics.contains(m) &&
          (r.metrics[m].is_number() || r.metrics[m].is_null())) {
        numeric.push_back(m);
        break;
      }
  std::vector<SummaryRow> rows;
  for (const std::string& k : order)
    for (const std::string& m : numeric) {
      std::vector<double> v;
      for (const RunResult* r : by_setting[k])
        if (r->metrics.contains(m) && r->metrics[m].is_number())
          v.push_back(r->metrics[m].get<double>());
      SummaryRow s;
      s.world = first[k]->world;
      for (const auto& [key, x] : first[k]->values) s.values.push_back(x);
      s.metric = m;
      s.n = int(v.size());
      s.mean = s.std = s.min = s.max = NAN;
      if (!v.empty()) {
        double sum = 0;
        for (double x : v) sum += x;
        s.mean = sum / double(v.size());
        s.min = *std::min_element(v.begin(), v.end());
        s.max = *std::max_element(v.begin(), v.end());
      }
      if (v.size() >= 2) {
        double ss = 0;
        for (double x : v) ss += (x - s.mean) * (x - s.mean);
        s.std = std::sqrt(ss / double(v.size() - 1));
      }
      rows.push_back(std::move(s));
    }
  return rows;
}

Table SummaryTable(const SweepPlan& plan, const std::vector<SummaryRow>& rows) {
  Table t;
  t.header = {"world"};
  t.header.insert(t.header.end(), plan.keys.begin(), plan.keys.end());
  t.header.insert(t.header.end(), {"metric", "n", "mean", "std", "min", "max"});
  for (const SummaryRow& s : rows) {
    std::vector<std::string> row = {s.world};
    row.insert(row.end(), s.values.begin(), s.values.end());
    row.insert(row.end(), {s.metric, std::to_string(s.n), FormatNumber(s.mean), FormatNumber(s.std),
                           FormatNumber(s.min), FormatNumber(s.max)});
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::vector<NamedPlot> MakePlots(const SweepPlan& plan, const std::vector<RunResult>& results) {
  std::vector<std::string> keys = plan.keys;
  std::set<std::string> worlds;
  for (const RunResult& r : results) worlds.insert(r.run.world);
  if (worlds.size() > 1) keys.push_back("world");
  if (keys.empty()) keys.push_back("seed");  // nothing varied: the spread over seeds
  const auto value_of = [](const SweepRun& run, const std::string& key) {
    if (key == "world") return run.world;
    if (key == "seed") return std::to_string(run.seed);
    for (const auto& [k, v] : run.values)
      if (k == key) return v;
    return std::string();
  };
  std::vector<NamedPlot> plots;
  for (const std::string& metric : MetricNames(plan, results)) {
    bool numeric = false;
    for (const RunResult& r : results)
      numeric |=
          r.state == RunState::kDone && r.metrics.contains(metric) && r.metrics[metric].is_number();
    if (!numeric) continue;
    for (const std::string& key : keys) {
      NamedPlot p;
      p.metric = metric;
      p.key = key;
      p.data.title = metric + " against " + key;
      p.data.x_label = key;
      p.data.y_label = metric;
      // x: numbers when every value is one, else categories in plan order
      std::vector<std::string> cats;
      bool all_numbers = true;
      for (const RunResult& r : results) {
        const std::string v = value_of(r.run, key);
        double x = 0;
        all_numbers &= ParseDouble(v, &x);
        if (std::find(cats.begin(), cats.end(), v) == cats.end()) cats.push_back(v);
      }
      if (!all_numbers) p.data.x_categories = cats;
      // series: the other keys (and world)
      std::vector<std::string> series_keys;
      std::map<std::string, std::map<double, std::vector<double>>> values;
      for (const RunResult& r : results) {
        std::string label;
        for (const std::string& k : keys)
          if (k != key) {
            if (!label.empty()) label += ", ";
            label += k + "=" + value_of(r.run, k);
          }
        if (std::find(series_keys.begin(), series_keys.end(), label) == series_keys.end())
          series_keys.push_back(label);
        if (r.state != RunState::kDone || !r.metrics.contains(metric) ||
            !r.metrics[metric].is_number())
          continue;
        const std::string v = value_of(r.run, key);
        double x = 0;
        if (all_numbers)
          ParseDouble(v, &x);
        else
          x = double(std::find(cats.begin(), cats.end(), v) - cats.begin());
        values[label][x].push_back(r.metrics[metric].get<double>());
      }
      for (const std::string& label : series_keys) {
        PlotSeries s;
        s.label = label.empty() ? "runs" : label;
        for (const auto& [x, ys] : values[label]) {
          double sum = 0;
          for (double y : ys) s.dots.emplace_back(x, y), sum += y;
          s.mean.emplace_back(x, sum / double(ys.size()));
        }
        p.data.series.push_back(std::move(s));
      }
      plots.push_back(std::move(p));
    }
  }
  return plots;
}

}  // namespace ceilsim::sweep
