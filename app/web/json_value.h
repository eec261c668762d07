#pragma once
// JSON for what browsers and scripts send to `ceilsim serve` (input batches, API commands) and
// what it answers, through nlohmann-json. Reading is strict RFC 8259 (nlohmann's parser: no
// comments, no trailing commas, no NaN, no leading zeros, UTF-8 checked) plus what ceilsim adds:
// no duplicate keys, nesting and size bounded, numbers that overflow a double refused. Anything
// else throws InputError saying what is wrong (and where, as the 1-based byte at which the
// parser stopped, when it is the parser that refuses), so the server answers 400.
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ceilsim::web {

// A read-only view of one value of a parsed document; it shares the document, so copies are
// cheap and a member outlives the value it came from. The accessors name `what` in their error.
class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  JsonValue();  // null
  explicit JsonValue(nlohmann::json value);

  Type type() const;
  bool is_null() const { return node_->is_null(); }
  bool is_bool() const { return node_->is_boolean(); }
  bool is_number() const { return node_->is_number(); }
  bool is_string() const { return node_->is_string(); }
  bool is_array() const { return node_->is_array(); }
  bool is_object() const { return node_->is_object(); }

  // Accessors throw InputError naming `what` when the type does not match.
  bool AsBool(const std::string& what) const;
  double AsNumber(const std::string& what) const;
  // A number that is an integer in [lo, hi].
  long long AsInt(const std::string& what, long long lo, long long hi) const;
  const std::string& AsString(const std::string& what) const;
  std::vector<JsonValue> AsArray(const std::string& what) const;
  std::map<std::string, JsonValue> AsObject(const std::string& what) const;
  // Object member, or nothing (also when this is not an object).
  std::optional<JsonValue> Find(const std::string& key) const;

  // The value itself, for code that uses nlohmann-json directly.
  const nlohmann::json& raw() const { return *node_; }

  static const char* TypeName(Type t);

 private:
  JsonValue(std::shared_ptr<const nlohmann::json> root, const nlohmann::json* node)
      : root_(std::move(root)), node_(node) {}

  std::shared_ptr<const nlohmann::json> root_;
  const nlohmann::json* node_;
};

struct JsonLimits {
  size_t max_bytes = 1 << 20;
  int max_depth = 16;  // the outermost value is at depth 0
};

// Parses exactly one JSON value (surrounding whitespace allowed); throws InputError.
JsonValue ParseJson(std::string_view text, const JsonLimits& limits = {});

// A string as a JSON string literal (controls escaped; bytes that are not UTF-8 become U+FFFD).
std::string JsonQuote(std::string_view s);

}  // namespace ceilsim::web
