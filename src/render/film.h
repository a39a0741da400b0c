#pragma once
// Linear float RGB pixels, row-major from the top-left.

#include "core/math.h"

#include <vector>

namespace whitted {

struct Film {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;  ///< 3 floats per pixel

  Film(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * h * 3, 0.f) {}
  Color at(int x, int y) const {
    size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set(int x, int y, Color c) {
    size_t i = (static_cast<size_t>(y) * width + x) * 3;
    rgb[i] = c.r;
    rgb[i + 1] = c.g;
    rgb[i + 2] = c.b;
  }
};

}  // namespace whitted
