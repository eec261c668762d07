#pragma once
// A minimal ordered JSON object writer for metrics files (flat dotted keys and nested objects).
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace ceilsim::cli {

class JsonObject {
 public:
  JsonObject& Add(const std::string& key, double v) {
    char buf[64];
    if (!std::isfinite(v))
      std::snprintf(buf, sizeof buf, "null");
    else
      std::snprintf(buf, sizeof buf, "%.9g", v);
    items_.emplace_back(key, buf);
    return *this;
  }
  JsonObject& Add(const std::string& key, long long v) {
    items_.emplace_back(key, std::to_string(v));
    return *this;
  }
  JsonObject& Add(const std::string& key, int v) { return Add(key, (long long)v); }
  JsonObject& Add(const std::string& key, size_t v) { return Add(key, (long long)v); }
  JsonObject& Add(const std::string& key, bool v) {
    items_.emplace_back(key, v ? "true" : "false");
    return *this;
  }
  JsonObject& Add(const std::string& key, const std::string& v) {
    items_.emplace_back(key, Quote(v));
    return *this;
  }
  JsonObject& Add(const std::string& key, const char* v) { return Add(key, std::string(v)); }
  JsonObject& Add(const std::string& key, const JsonObject& v) {
    items_.emplace_back(key, v.Dump(1));
    return *this;
  }
  std::string Dump(int indent = 0) const {
    const std::string pad(size_t(2 * indent + 2), ' '), end(size_t(2 * indent), ' ');
    std::string s = "{\n";
    for (size_t i = 0; i < items_.size(); ++i)
      s += pad + Quote(items_[i].first) + ": " + items_[i].second +
           (i + 1 < items_.size() ? ",\n" : "\n");
    return s + end + "}";
  }
  static std::string Quote(const std::string& v) {
    std::string q = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\')
        q += '\\', q += c;
      else if (c == '\n')
        q += "\\n";
      else if (static_cast<unsigned char>(c) < 0x20) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", c);
        q += b;
      } else
        q += c;
    }
    return q + "\"";
  }

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace ceilsim::cli
