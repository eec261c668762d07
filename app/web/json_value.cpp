#include "web/json_value.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ceilsim/core/error.h"

namespace ceilsim::web {

const char* JsonValue::TypeName(Type t) {
  switch (t) {
    case Type::kNull: return "null";
    case Type::kBool: return "a boolean";
    case Type::kNumber: return "a number";
    case Type::kString: return "a string";
    case Type::kArray: return "an array";
    case Type::kObject: return "an object";
  }
  return "?";
}

namespace {
[[noreturn]] void WrongType(const std::string& what, const char* want, JsonValue::Type got) {
  throw InputError(what + ": expected " + want + ", got " + JsonValue::TypeName(got));
}
}  // namespace

bool JsonValue::AsBool(const std::string& what) const {
  if (type_ != Type::kBool) WrongType(what, "a boolean", type_);
  return bool_;
}
double JsonValue::AsNumber(const std::string& what) const {
  if (type_ != Type::kNumber) WrongType(what, "a number", type_);
  return number_;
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
  if (type_ != Type::kString) WrongType(what, "a string", type_);
  return string_;
}
const std::vector<JsonValue>& JsonValue::AsArray(const std::string& what) const {
  if (type_ != Type::kArray) WrongType(what, "an array", type_);
  return array_;
}
const std::map<std::string, JsonValue>& JsonValue::AsObject(const std::string& what) const {
  if (type_ != Type::kObject) WrongType(what, "an object", type_);
  return object_;
}
const JsonValue* JsonValue::Find(const std::string& key) const {
  if (type_ != Type::kObject) return nullptr;
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &it->second;
}

JsonValue JsonValue::Bool(bool b) {
  JsonValue v;
  v.type_ = Type::kBool;
  v.bool_ = b;
  return v;
}
JsonValue JsonValue::Number(double d) {
  JsonValue v;
  v.type_ = Type::kNumber;
  v.number_ = d;
  return v;
}
JsonValue JsonValue::String(std::string s) {
  JsonValue v;
  v.type_ = Type::kString;
  v.string_ = std::move(s);
  return v;
}
JsonValue JsonValue::Array(std::vector<JsonValue> items) {
  JsonValue v;
  v.type_ = Type::kArray;
  v.array_ = std::move(items);
  return v;
}
JsonValue JsonValue::Object(std::map<std::string, JsonValue> members) {
  JsonValue v;
  v.type_ = Type::kObject;
  v.object_ = std::move(members);
  return v;
}

namespace {

// Recursive descent over RFC 8259's grammar.
class Parser {
 public:
  Parser(std::string_view text, const JsonLimits& limits) : s_(text), limits_(limits) {}

  JsonValue ParseDocument() {
    if (s_.size() > limits_.max_bytes)
      throw InputError("JSON: body of " + std::to_string(s_.size()) + " bytes exceeds the limit of " +
                       std::to_string(limits_.max_bytes));
    SkipSpace();
    JsonValue v = ParseValue(0);
    SkipSpace();
    if (i_ != s_.size()) Fail("unexpected data after the value");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError("JSON at byte " + std::to_string(i_) + ": " + why);
  }
  bool AtEnd() const { return i_ >= s_.size(); }
  char Peek() const { return AtEnd() ? '\0' : s_[i_]; }
  void SkipSpace() {
    while (!AtEnd() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  void Expect(std::string_view word) {
    if (s_.substr(i_, word.size()) != word) Fail("invalid literal");
    i_ += word.size();
  }

  JsonValue ParseValue(int depth) {
    if (depth > limits_.max_depth) Fail("nesting deeper than " + std::to_string(limits_.max_depth));
    switch (Peek()) {
      case '{': return ParseObject(depth);
      case '[': return ParseArray(depth);
      case '"': return JsonValue::String(ParseString());
      case 't': Expect("true"); return JsonValue::Bool(true);
      case 'f': Expect("false"); return JsonValue::Bool(false);
      case 'n': Expect("null"); return JsonValue::Null();
      default:
        if (Peek() == '-' || (Peek() >= '0' && Peek() <= '9')) return ParseNumber();
        if (AtEnd()) Fail("unexpected end of input");
        Fail(std::string("unexpected character '") + Peek() + "'");
    }
  }

  JsonValue ParseObject(int depth) {
    ++i_;  // {
    std::map<std::string, JsonValue> members;
    SkipSpace();
    if (Peek() == '}') {
      ++i_;
      return JsonValue::Object(std::move(members));
    }
    for (;;) {
      SkipSpace();
      if (Peek() != '"') Fail("expected a string key");
      std::string key = ParseString();
      SkipSpace();
      if (Peek() != ':') Fail("expected ':'");
      ++i_;
      SkipSpace();
      JsonValue v = ParseValue(depth + 1);
      if (!members.emplace(key, std::move(v)).second) Fail("duplicate key \"" + key + "\"");
      SkipSpace();
      if (Peek() == ',') {
        ++i_;
        continue;
      }
      if (Peek() == '}') {
        ++i_;
        return JsonValue::Object(std::move(members));
      }
      Fail("expected ',' or '}'");
    }
  }

  JsonValue ParseArray(int depth) {
    ++i_;  // [
    std::vector<JsonValue> items;
    SkipSpace();
    if (Peek() == ']') {
      ++i_;
      return JsonValue::Array(std::move(items));
    }
    for (;;) {
      SkipSpace();
      items.push_back(ParseValue(depth + 1));
      SkipSpace();
      if (Peek() == ',') {
        ++i_;
        continue;
      }
      if (Peek() == ']') {
        ++i_;
        return JsonValue::Array(std::move(items));
      }
      Fail("expected ',' or ']'");
    }
  }

  // number = [ minus ] int [ frac ] [ exp ]; int = zero / ( digit1-9 *DIGIT )
  JsonValue ParseNumber() {
    const size_t start = i_;
    auto digits = [&] {
      const size_t d0 = i_;
      while (!AtEnd() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
      return i_ - d0;
    };
    if (Peek() == '-') ++i_;
    if (Peek() == '0') {
      ++i_;
      if (Peek() >= '0' && Peek() <= '9') Fail("leading zero in a number");
    } else if (digits() == 0) {
      Fail("expected a digit");
    }
    if (Peek() == '.') {
      ++i_;
      if (digits() == 0) Fail("expected a digit after '.'");
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++i_;
      if (Peek() == '+' || Peek() == '-') ++i_;
      if (digits() == 0) Fail("expected a digit in the exponent");
    }
    const std::string text(s_.substr(start, i_ - start));
    const double d = std::strtod(text.c_str(), nullptr);
    if (!std::isfinite(d)) Fail("number " + text + " out of range");
    return JsonValue::Number(d);
  }

  unsigned Hex4() {
    if (i_ + 4 > s_.size()) Fail("short \\u escape");
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s_[i_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= unsigned(c - '0');
      else if (c >= 'a' && c <= 'f') v |= unsigned(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= unsigned(c - 'A' + 10);
      else Fail("bad hex digit in \\u escape");
    }
    return v;
  }

  static void AppendUtf8(std::string* out, uint32_t cp) {
    if (cp < 0x80) {
      *out += char(cp);
    } else if (cp < 0x800) {
      *out += char(0xC0 | (cp >> 6));
      *out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      *out += char(0xE0 | (cp >> 12));
      *out += char(0x80 | ((cp >> 6) & 0x3F));
      *out += char(0x80 | (cp & 0x3F));
    } else {
      *out += char(0xF0 | (cp >> 18));
      *out += char(0x80 | ((cp >> 12) & 0x3F));
      *out += char(0x80 | ((cp >> 6) & 0x3F));
      *out += char(0x80 | (cp & 0x3F));
    }
  }

  // Copies one UTF-8 sequence starting at i_, checking it is well formed (RFC 3629).
  void CopyUtf8(std::string* out) {
    const auto b0 = static_cast<unsigned char>(s_[i_]);
    int n = 0;
    uint32_t cp = 0;
    if (b0 >= 0xC2 && b0 <= 0xDF) n = 1, cp = b0 & 0x1F;
    else if (b0 >= 0xE0 && b0 <= 0xEF) n = 2, cp = b0 & 0x0F;
    else if (b0 >= 0xF0 && b0 <= 0xF4) n = 3, cp = b0 & 0x07;
    else Fail("invalid UTF-8");
    if (i_ + size_t(n) >= s_.size()) Fail("truncated UTF-8");
    for (int k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s_[i_ + size_t(k)]);
      if ((b & 0xC0) != 0x80) Fail("invalid UTF-8");
      cp = (cp << 6) | (b & 0x3F);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      Fail("invalid UTF-8");
    out->append(s_.substr(i_, size_t(n) + 1));
    i_ += size_t(n) + 1;
  }

  std::string ParseString() {
    ++i_;  // opening quote
    std::string out;
    for (;;) {
      if (AtEnd()) Fail("unterminated string");
      const auto c = static_cast<unsigned char>(s_[i_]);
      if (c == '"') {
        ++i_;
        return out;
      }
      if (c < 0x20) Fail("control character in a string");
      if (c == '\\') {
        ++i_;
        if (AtEnd()) Fail("unterminated escape");
        const char e = s_[i_++];
        switch (e) {
          case '"': out += '"'; break;
          case '\\': out += '\\'; break;
          case '/': out += '/'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case 'u': {
            uint32_t cp = Hex4();
            if (cp >= 0xD800 && cp <= 0xDBFF) {
              if (s_.substr(i_, 2) != "\\u") Fail("lone high surrogate");
              i_ += 2;
              const uint32_t lo = Hex4();
              if (lo < 0xDC00 || lo > 0xDFFF) Fail("bad low surrogate");
              cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
              Fail("lone low surrogate");
            }
            AppendUtf8(&out, cp);
            break;
          }
          default: --i_; Fail(std::string("bad escape '\\") + e + "'");
        }
      } else if (c < 0x80) {
        out += char(c);
        ++i_;
      } else {
        CopyUtf8(&out);
      }
    }
  }

  std::string_view s_;
  JsonLimits limits_;
  size_t i_ = 0;
};

}  // namespace

JsonValue ParseJson(std::string_view text, const JsonLimits& limits) {
  return Parser(text, limits).ParseDocument();
}

std::string JsonQuote(std::string_view s) {
  std::string q = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"') q += "\\\"";
    else if (c == '\\') q += "\\\\";
    else if (c == '\n') q += "\\n";
    else if (c == '\r') q += "\\r";
    else if (c == '\t') q += "\\t";
    else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", unsigned(c));
      q += b;
    } else q += ch;
  }
  return q + "\"";
}

}  // namespace ceilsim::web
