#pragma once
// The limits `ceilsim serve` holds slow and hostile clients to (connection_guard.h).
#include <chrono>

namespace ceilsim::web {

struct GuardOptions {
  std::chrono::milliseconds header_timeout{4000};  // whole request header, from accept / idle end
  std::chrono::milliseconds body_timeout{10000};   // whole request body, after its header
  std::chrono::milliseconds evict_after{250};      // a header missing this long may be evicted
  int max_per_client = 64;                         // connections one address may hold
  int max_waiting_per_client = 16;                 // of them, still waiting for a complete header
  int max_connections = 512;                       // all addresses together (also the thread cap)
};

}  // namespace ceilsim::web
