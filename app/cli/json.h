#pragma once
// An ordered JSON object for metrics files and --json output (flat dotted keys and nested
// objects), written through nlohmann-json. Numbers keep 9 significant digits (what the
// metrics need, and the same figures on every build); a non-finite number is written as null.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

namespace ceilsim::cli {

class JsonObject {
 public:
  JsonObject() : json_(nlohmann::ordered_json::object()) {}

  JsonObject& Add(const std::string& key, double v) {
    if (!std::isfinite(v)) {
      json_[key] = nullptr;
      return *this;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    json_[key] = std::strtod(buf, nullptr);
    return *this;
  }
  JsonObject& Add(const std::string& key, long long v) {
    json_[key] = v;
    return *this;
  }
  JsonObject& Add(const std::string& key, int v) { return Add(key, (long long)v); }
  JsonObject& Add(const std::string& key, size_t v) { return Add(key, (long long)v); }
  JsonObject& Add(const std::string& key, bool v) {
    json_[key] = v;
    return *this;
  }
  JsonObject& Add(const std::string& key, const std::string& v) {
    json_[key] = v;
    return *this;
  }
  JsonObject& Add(const std::string& key, const char* v) { return Add(key, std::string(v)); }
  JsonObject& Add(const std::string& key, const JsonObject& v) {
    json_[key] = v.json_;
    return *this;
  }
  // Two-space indented; bytes of a string that are not UTF-8 are written as U+FFFD.
  std::string Dump() const {
    return json_.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  }
  const nlohmann::ordered_json& raw() const { return json_; }

 private:
  nlohmann::ordered_json json_;
};

}  // namespace ceilsim::cli
