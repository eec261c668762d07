#pragma once
// The --token check: a request carries the token as "Authorization: Bearer T", as "?token=T" or
// in the cookie the page sets ("ceilsim_token=T"). Compared in constant time (the time depends
// only on the lengths), so the answer's timing does not reveal how many bytes matched.
#include <string>
#include <string_view>

namespace ceilsim::web {

bool ConstantTimeEquals(std::string_view a, std::string_view b);

// Value of `name` in a Cookie header ("a=1; ceilsim_token=xyz"), or "" when absent.
std::string CookieValue(std::string_view cookie_header, std::string_view name);

// True when any of the three carriers holds exactly `token` (an empty token accepts all).
bool TokenAccepted(std::string_view token, std::string_view authorization_header,
                   std::string_view query_token, std::string_view cookie_header);

// A token must be 8..256 printable ASCII characters without spaces, ';', ',' or quotes, so that it
// survives a header, a query and a cookie unchanged; throws InputError otherwise.
void ValidateToken(const std::string& token);

// A fresh token of 32 hex digits (128 bits) from the kernel's random source (getrandom), for a
// server that listens beyond loopback without --token. Throws std::runtime_error if the kernel
// gives no randomness.
std::string RandomToken();

}  // namespace ceilsim::web
