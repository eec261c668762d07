#include "ceilsim/eval/association.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace ceilsim::eval {

std::vector<std::pair<size_t, size_t>> Associate(const std::vector<StampedPose>& first,
                                                 const std::vector<StampedPose>& second,
                                                 const AssociationOptions& options) {
  // Candidates within the window: search `second` sorted by time instead of all pairs.
  std::vector<size_t> order(second.size());
  for (size_t j = 0; j < order.size(); ++j) order[j] = j;
  auto time_of = [&](size_t j) { return second[j].timestamp + options.offset; };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return time_of(a) < time_of(b); });
  std::vector<std::tuple<double, size_t, size_t>> candidates;
  for (size_t i = 0; i < first.size(); ++i) {
    const double t = first[i].timestamp;
    auto it = std::lower_bound(order.begin(), order.end(), t - options.max_difference,
                               [&](size_t j, double v) { return time_of(j) < v; });
    for (; it != order.end() && time_of(*it) <= t + options.max_difference; ++it) {
      const double d = std::abs(t - time_of(*it));
      if (d < options.max_difference) candidates.emplace_back(d, i, *it);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> used_first(first.size(), 0), used_second(second.size(), 0);
  std::vector<std::pair<size_t, size_t>> matches;
  for (const auto& [d, i, j] : candidates) {
    if (used_first[i] || used_second[j]) continue;
    used_first[i] = used_second[j] = 1;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

}  // namespace ceilsim::eval
