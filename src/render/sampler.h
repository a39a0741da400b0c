#pragma once
// Pixel sample positions: the centre for one sample, otherwise stratified
// (jittered on a sqrt(N) x sqrt(N) grid when N is a square, N-rooks when not),
// all drawn from the counter-based generator so the result is thread-independent.

#include "core/math.h"
#include "core/rng.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace whitted {

class PixelSampler {
 public:
  PixelSampler(int spp, uint64_t seed) : spp_(spp), seed_(seed) {
    int r = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
    grid_ = r * r == spp ? r : 0;
    stride_ = std::max(1, static_cast<int>(spp * 0.618));
    while (std::gcd(stride_, spp) != 1) ++stride_;
  }

  int spp() const { return spp_; }

  /// Offset in [0,1)^2 within pixel `pixel_index` of sample `s`.
  Vec2 sample(uint64_t pixel_index, int s) const {
    if (spp_ == 1) return {0.5f, 0.5f};
    CounterRng rng(seed_, pixel_index, static_cast<uint64_t>(s));
    if (grid_ > 0) {
      int sx = s % grid_, sy = s / grid_;
      return {(sx + rng.uniform(0)) / grid_, (sy + rng.uniform(1)) / grid_};
    }
    // N-rooks: x stratum s, y stratum a permutation s -> (a s + b) mod N with
    // gcd(a, N) = 1 and a per-pixel shift b, so each row and column holds one sample.
    uint64_t b = static_cast<uint64_t>(CounterRng(seed_, pixel_index, ~0ull).uniform(0) * spp_);
    int sy = static_cast<int>((static_cast<uint64_t>(stride_) * s + b) % spp_);
    return {(s + rng.uniform(0)) / spp_, (sy + rng.uniform(1)) / spp_};
  }

 private:
  int spp_;
  uint64_t seed_;
  int grid_;
  int stride_;
};

}  // namespace whitted
