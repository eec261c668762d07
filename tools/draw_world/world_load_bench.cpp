// world_load_bench: how long loading a world takes (docs/world.md "Benchmarks").
// Usage: world_load_bench [world.yaml ...]   (always times the default world)
// Prints the median of 5 runs of the whole load (decode, parse, Finalize) and of Finalize alone,
// as process CPU time (std::clock), which a busy shared machine disturbs less than wall time.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "ceilsim/world/world_loader.h"

namespace {

double MedianMs(const std::function<void()>& f) {
  std::vector<double> ms;
  for (int i = 0; i < 5; ++i) {
    const std::clock_t t0 = std::clock();
    f();
    ms.push_back(1000.0 * double(std::clock() - t0) / CLOCKS_PER_SEC);
  }
  std::sort(ms.begin(), ms.end());
  return ms[2];
}

void Bench(const std::string& name, const std::function<ceilsim::World()>& load) {
  ceilsim::World w = load();
  const double load_ms = MedianMs([&] { w = load(); });
  const double finalize_ms = MedianMs([&] { w.Finalize(); });
  std::printf("%-28s %5d x %-5d cells  load %8.2f ms CPU  Finalize %8.2f ms CPU\n", name.c_str(), w.cols, w.rows, load_ms,
              finalize_ms);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Bench("default", [] { return ceilsim::DefaultWorld(); });
    for (int i = 1; i < argc; ++i) Bench(argv[i], [&] { return ceilsim::LoadWorld(argv[i]); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "world_load_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
