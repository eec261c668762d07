// The command JSON of POST /api/command: ParseJson with the server's limits (64 KiB), then
// every value walked through the typed accessors; every string must survive JsonQuote and a
// second parse unchanged.
#include <cstdlib>

#include "ceilsim/core/error.h"
#include "web/json_value.h"

namespace {

using ceilsim::web::JsonValue;

void Walk(const JsonValue& v) {
  switch (v.type()) {
    case JsonValue::Type::kArray:
      for (const JsonValue& item : v.AsArray("a")) Walk(item);
      break;
    case JsonValue::Type::kObject:
      for (const auto& [key, member] : v.AsObject("o")) {
        if (ceilsim::web::ParseJson(ceilsim::web::JsonQuote(key)).AsString("k") != key)
          std::abort();
        Walk(member);
      }
      break;
    case JsonValue::Type::kString: {
      const std::string& s = v.AsString("s");
      if (ceilsim::web::ParseJson(ceilsim::web::JsonQuote(s)).AsString("s") != s) std::abort();
      break;
    }
    case JsonValue::Type::kNumber:
      try {
        (void)v.AsInt("n", -1000, 1000);
      } catch (const ceilsim::InputError&) {
      }
      break;
    default:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ceilsim::web::JsonLimits limits;
  limits.max_bytes = 64 * 1024;  // as web_server.cpp's POST /api/command
  try {
    const JsonValue command = ceilsim::web::ParseJson(
        std::string_view(reinterpret_cast<const char*>(data), size), limits);
    command.AsObject("command");
    Walk(command);
  } catch (const ceilsim::InputError&) {
  }
  return 0;
}
