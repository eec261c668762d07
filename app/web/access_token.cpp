#include "web/access_token.h"

#include <sys/random.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "ceilsim/core/error.h"

namespace ceilsim::web {

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  // Every byte of the longer string is visited whatever matches; the lengths are not secret.
  const size_t n = a.size() > b.size() ? a.size() : b.size();
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (size_t i = 0; i < n; ++i) {
    const unsigned ca = i < a.size() ? static_cast<unsigned char>(a[i]) : 0u;
    const unsigned cb = i < b.size() ? static_cast<unsigned char>(b[i]) : 0u;
    diff |= ca ^ cb;
  }
  volatile unsigned sink = diff;  // keep the loop from being short-circuited
  return sink == 0;
}

std::string CookieValue(std::string_view header, std::string_view name) {
  size_t i = 0;
  while (i < header.size()) {
    while (i < header.size() && (header[i] == ' ' || header[i] == ';')) ++i;
    const size_t end = header.find(';', i);
    const std::string_view pair = header.substr(i, end == std::string_view::npos ? header.size() - i : end - i);
    const size_t eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == name) return std::string(pair.substr(eq + 1));
    if (end == std::string_view::npos) break;
    i = end + 1;
  }
  return "";
}

bool TokenAccepted(std::string_view token, std::string_view authorization, std::string_view query_token,
                   std::string_view cookie_header) {
  if (token.empty()) return true;
  bool ok = false;
  constexpr std::string_view kBearer = "Bearer ";
  if (authorization.substr(0, kBearer.size()) == kBearer)
    ok |= ConstantTimeEquals(authorization.substr(kBearer.size()), token);
  if (!query_token.empty()) ok |= ConstantTimeEquals(query_token, token);
  const std::string cookie = CookieValue(cookie_header, "ceilsim_token");
  if (!cookie.empty()) ok |= ConstantTimeEquals(cookie, token);
  return ok;
}

std::string RandomToken() {
  unsigned char bytes[16];
  size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("getrandom failed: ") + std::strerror(errno));
    got += size_t(n);
  }
  static const char kHex[] = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) {
    token += kHex[b >> 4];
    token += kHex[b & 15];
  }
  return token;
}

void ValidateToken(const std::string& token) {
  if (token.size() < 8 || token.size() > 256)
    throw InputError("--token: must be 8 to 256 characters long (got " + std::to_string(token.size()) + ")");
  for (char c : token) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u >= 0x7F || c == ';' || c == ',' || c == '"' || c == '\'' || c == '\\' || c == '%' ||
        c == '&' || c == '=' || c == '+' || c == '#' || c == '?')
      throw InputError(std::string("--token: character '") + c +
                       "' is not allowed (use letters, digits and - _ . ~ ! * etc.)");
  }
}

}  // namespace ceilsim::web
