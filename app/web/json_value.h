#pragma once
// A small strict JSON reader (RFC 8259) for what browsers and scripts send to `ceilsim serve`:
// input batches and API commands. Strict: no comments, no trailing commas, no NaN, no leading
// zeros, no duplicate keys, UTF-8 checked, nesting and size bounded. Anything else throws
// InputError saying where (byte offset) and what is wrong, so the server answers 400.
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ceilsim::web {

class JsonValue {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_bool() const { return type_ == Type::kBool; }
  bool is_number() const { return type_ == Type::kNumber; }
  bool is_string() const { return type_ == Type::kString; }
  bool is_array() const { return type_ == Type::kArray; }
  bool is_object() const { return type_ == Type::kObject; }

  // Accessors throw InputError naming `what` when the type does not match.
  bool AsBool(const std::string& what) const;
  double AsNumber(const std::string& what) const;
  // A number that is an integer in [lo, hi].
  long long AsInt(const std::string& what, long long lo, long long hi) const;
  const std::string& AsString(const std::string& what) const;
  const std::vector<JsonValue>& AsArray(const std::string& what) const;
  const std::map<std::string, JsonValue>& AsObject(const std::string& what) const;
  // Object member or nullptr.
  const JsonValue* Find(const std::string& key) const;

  static JsonValue Null() { return JsonValue(); }
  static JsonValue Bool(bool b);
  static JsonValue Number(double d);
  static JsonValue String(std::string s);
  static JsonValue Array(std::vector<JsonValue> items);
  static JsonValue Object(std::map<std::string, JsonValue> members);

  static const char* TypeName(Type t);

 private:
  Type type_ = Type::kNull;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> array_;
  std::map<std::string, JsonValue> object_;
};

struct JsonLimits {
  size_t max_bytes = 1 << 20;
  int max_depth = 16;
};

// Parses exactly one JSON value (surrounding whitespace allowed); throws InputError.
JsonValue ParseJson(std::string_view text, const JsonLimits& limits = {});

// Quotes a string as a JSON string literal (UTF-8 passed through, controls escaped).
std::string JsonQuote(std::string_view s);

}  // namespace ceilsim::web
