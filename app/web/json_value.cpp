#include "web/json_value.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "ceilsim/core/error.h"

namespace ceilsim::web {

using nlohmann::json;

JsonValue::JsonValue() : JsonValue(json()) {}

JsonValue::JsonValue(json value) {
  root_ = std::make_shared<const json>(std::move(value));
  node_ = root_.get();
}

JsonValue::Type JsonValue::type() const {
  if (node_->is_boolean()) return Type::kBool;
  if (node_->is_number()) return Type::kNumber;
  if (node_->is_string()) return Type::kString;
  if (node_->is_array()) return Type::kArray;
  if (node_->is_object()) return Type::kObject;
  return Type::kNull;  // null, and the binary and discarded kinds the parser never makes
}

const char* JsonValue::TypeName(Type t) {
  switch (t) {
    case Type::kNull:
      return "null";
    case Type::kBool:
      return "a boolean";
    case Type::kNumber:
      return "a number";
    case Type::kString:
      return "a string";
    case Type::kArray:
      return "an array";
    case Type::kObject:
      return "an object";
  }
  return "?";
}

namespace {
[[noreturn]] void WrongType(const std::string& what, const char* want, JsonValue::Type got) {
  throw InputError(what + ": expected " + want + ", got " + JsonValue::TypeName(got));
}
}  // namespace

bool JsonValue::AsBool(const std::string& what) const {
  if (!is_bool()) WrongType(what, "a boolean", type());
  return node_->get<bool>();
}
double JsonValue::AsNumber(const std::string& what) const {
  if (!is_number()) WrongType(what, "a number", type());
  return node_->get<double>();
}
long long JsonValue::AsInt(const std::string& what, long long lo, long long hi) const {
  const double d = AsNumber(what);
  if (!(d >= double(lo) && d <= double(hi)) || d != std::floor(d)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ": %.17g is not an integer in [%lld, %lld]", d, lo, hi);
    throw InputError(what + buf);
  }
  return static_cast<long long>(d);
}
const std::string& JsonValue::AsString(const std::string& what) const {
  if (!is_string()) WrongType(what, "a string", type());
  return node_->get_ref<const std::string&>();
}
std::vector<JsonValue> JsonValue::AsArray(const std::string& what) const {
  if (!is_array()) WrongType(what, "an array", type());
  std::vector<JsonValue> items;
  items.reserve(node_->size());
  for (const json& item : *node_) items.push_back(JsonValue(root_, &item));
  return items;
}
std::map<std::string, JsonValue> JsonValue::AsObject(const std::string& what) const {
  if (!is_object()) WrongType(what, "an object", type());
  std::map<std::string, JsonValue> members;
  for (auto it = node_->begin(); it != node_->end(); ++it)
    members.emplace(it.key(), JsonValue(root_, &it.value()));
  return members;
}
std::optional<JsonValue> JsonValue::Find(const std::string& key) const {
  if (!is_object()) return std::nullopt;
  const auto it = node_->find(key);
  if (it == node_->end()) return std::nullopt;
  return JsonValue(root_, &*it);
}

namespace {

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 1,
// column 5: " prefix (the byte offset says where).
std::string Reason(const std::string& what) {
  const size_t bracket = what.find("] ");
  std::string s = bracket == std::string::npos ? what : what.substr(bracket + 2);
  const size_t colon = s.find(": ");
  if (s.rfind("parse error", 0) == 0 && colon != std::string::npos) s = s.substr(colon + 2);
  return s;
}

}  // namespace

JsonValue ParseJson(std::string_view text, const JsonLimits& limits) {
  if (text.size() > limits.max_bytes)
    throw InputError("JSON: body of " + std::to_string(text.size()) +
                     " bytes exceeds the limit of " + std::to_string(limits.max_bytes));
  // The parser calls back on every event with the nesting depth: the limit and the duplicate
  // keys are checked there, before anything deeper is read. The parser keeps its own stack
  // (it does not recurse), so any depth of input is safe to reject this way.
  std::vector<std::set<std::string>> keys;  // the keys seen so far in each open object
  const auto check = [&](int depth, json::parse_event_t event, json& parsed) {
    const bool opens =
        event == json::parse_event_t::object_start || event == json::parse_event_t::array_start;
    if ((opens || event == json::parse_event_t::value) && depth > limits.max_depth)
      throw InputError("JSON: nesting deeper than " + std::to_string(limits.max_depth));
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.back().insert(parsed.get<std::string>()).second)
      throw InputError("JSON: duplicate key " + parsed.dump());
    return true;
  };
  try {
    return JsonValue(json::parse(text.begin(), text.end(), check));
  } catch (const json::parse_error& e) {
    throw InputError("JSON at byte " + std::to_string(e.byte) + ": " + Reason(e.what()));
  } catch (const json::out_of_range& e) {  // 406: a number beyond a double's range
    throw InputError("JSON: " + Reason(e.what()) + " (out of range)");
  } catch (const json::exception& e) {
    throw InputError("JSON: " + Reason(e.what()));
  }
}

std::string JsonQuote(std::string_view s) {
  return json(std::string(s)).dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace ceilsim::web
