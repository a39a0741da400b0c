#pragma once
// Adaptive supersampling in the manner of POV-Ray's method 2: a pixel starts
// from the rays through its four corners (shared with its neighbours); where
// those differ by more than a threshold the pixel is split into four, the five
// new lattice points are traced, and each quarter is judged the same way, down
// to a maximum depth. A leaf square is the mean of its corners and a pixel the
// mean of its quarters, so depth 0 is the SPD's corner average.
//
// Every sample sits on a fixed lattice of (2^depth + 1)^2 points per pixel and
// is a pure function of its position, so the result does not depend on the
// order pixels are visited in, nor on the thread count.

#include "core/math.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace whitted {

struct AdaptiveAa {
  float threshold = 0.3f;  ///< POV-Ray's default antialias_threshold
  int depth = 3;           ///< at most (2^depth + 1)^2 samples per pixel
};

/// The deepest subdivision `--aa-depth` accepts: 65 x 65 lattice points.
inline constexpr int kMaxAaDepth = 6;

/// How different two samples look: the summed per-channel difference of the
/// displayable values (clamped to [0, 1]), as POV-Ray compares colours; HDR
/// highlights beyond 1 alias no more visibly than white does.
inline float sample_difference(Color a, Color b) {
  const Color ca = glm::clamp(a, Color(0.f), Color(1.f));
  const Color cb = glm::clamp(b, Color(0.f), Color(1.f));
  const Color d = glm::abs(ca - cb);
  return d.r + d.g + d.b;
}

/// One pixel's lattice, reused from pixel to pixel by a worker.
class AdaptivePixel {
 public:
  explicit AdaptivePixel(int depth)
      : depth_(std::clamp(depth, 0, kMaxAaDepth)),
        n_((1 << depth_) + 1),
        value_(static_cast<size_t>(n_) * n_),
        traced_(value_.size()) {}

  /// Lattice points per side: lattice point (i, j) is at (i, j) / (side() - 1)
  /// of the pixel from its top-left corner.
  int side() const { return n_; }

  /// The pixel's value from its four corners (top-left, top-right, bottom-left,
  /// bottom-right); `trace(i, j)` returns the sample at an inner or edge lattice
  /// point and is called at most once per point.
  template <class Trace>
  Color resolve(Color c00, Color c10, Color c01, Color c11, float threshold, Trace&& trace) {
    std::fill(traced_.begin(), traced_.end(), uint8_t{0});
    traced_count_ = 0;
    const int last = n_ - 1;
    store(0, 0, c00);
    store(last, 0, c10);
    store(0, last, c01);
    store(last, last, c11);
    return square(0, 0, last, 0, threshold, trace);
  }

  /// Samples traced by the last resolve(), the four corners excluded.
  int traced() const { return traced_count_; }

 private:
  void store(int i, int j, Color c) {
    const size_t k = static_cast<size_t>(j) * n_ + i;
    value_[k] = c;
    traced_[k] = 1;
  }

  template <class Trace>
  Color at(int i, int j, Trace& trace) {
    const size_t k = static_cast<size_t>(j) * n_ + i;
    if (!traced_[k]) {
      value_[k] = trace(i, j);
      traced_[k] = 1;
      ++traced_count_;
    }
    return value_[k];
  }

  template <class Trace>
  Color square(int i, int j, int size, int level, float threshold, Trace& trace) {
    const Color c00 = at(i, j, trace), c10 = at(i + size, j, trace);
    const Color c01 = at(i, j + size, trace), c11 = at(i + size, j + size, trace);
    const bool split =
        level < depth_ &&
        std::max({sample_difference(c00, c10), sample_difference(c00, c01),
                  sample_difference(c00, c11), sample_difference(c10, c01),
                  sample_difference(c10, c11), sample_difference(c01, c11)}) > threshold;
    if (!split) return 0.25f * (c00 + c10 + c01 + c11);
    const int h = size / 2;
    return 0.25f * (square(i, j, h, level + 1, threshold, trace) +
                    square(i + h, j, h, level + 1, threshold, trace) +
                    square(i, j + h, h, level + 1, threshold, trace) +
                    square(i + h, j + h, h, level + 1, threshold, trace));
  }

  int depth_;
  int n_;
  std::vector<Color> value_;
  std::vector<uint8_t> traced_;
  int traced_count_ = 0;
};

}  // namespace whitted
