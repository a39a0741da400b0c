#pragma once
// A counter-based random number generator: every value is a pure function of
// (seed, pixel, sample, dimension), so any thread count or tile order draws the
// same numbers and renders the same bytes.

#include <cstdint>

namespace whitted {

/// The splitmix64 finaliser (Steele et al. 2014), a good 64-bit mixing function.
constexpr uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class CounterRng {
 public:
  constexpr CounterRng(uint64_t seed, uint64_t pixel, uint64_t sample)
      : key_(mix64(mix64(mix64(seed + 0x9E3779B97F4A7C15ull) ^ pixel) ^ sample)) {}

  /// A uniform float in [0, 1) for dimension `dim` of this key.
  constexpr float uniform(uint32_t dim) const {
    uint64_t bits = mix64(key_ ^ (0x9E3779B97F4A7C15ull * (dim + 1)));
    return static_cast<float>(bits >> 40) * 0x1p-24f;
  }

 private:
  uint64_t key_;
};

}  // namespace whitted
