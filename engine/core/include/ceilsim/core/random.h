#pragma once
// Counter-based randomness: a value is a pure function of (seed, stream, index), so results
// are bit-identical whatever the thread count or the order pixels are visited in.
#include <cmath>
#include <cstdint>

namespace ceilsim {

// SplitMix64 finaliser (Steele, Lea & Flood 2014).
constexpr uint64_t Mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline uint64_t Hash3(uint64_t seed, uint64_t stream, uint64_t index) {
  return Mix64(Mix64(Mix64(seed) ^ stream) ^ index);
}

// Uniform in [0, 1) with 53 random bits.
inline double Uniform01(uint64_t seed, uint64_t stream, uint64_t index) {
  return double(Hash3(seed, stream, index) >> 11) * 0x1.0p-53;
}

// Standard normal by Box-Muller from two counter draws.
inline double Gaussian(uint64_t seed, uint64_t stream, uint64_t index) {
  const double u1 = 1.0 - Uniform01(seed, stream, 2 * index);  // (0, 1]
  const double u2 = Uniform01(seed, stream, 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

// A sequential generator over the same counter scheme, for code that draws in order.
class Rng {
 public:
  explicit Rng(uint64_t seed, uint64_t stream = 0) : seed_(seed), stream_(stream) {}
  double Uniform() { return Uniform01(seed_, stream_, counter_++); }
  double Normal() { return Gaussian(seed_, stream_, counter_++); }
  uint64_t Bits() { return Hash3(seed_, stream_, counter_++); }

 private:
  uint64_t seed_, stream_, counter_ = 0;
};

}  // namespace ceilsim
