#pragma once
// Error of an image against a reference, as NUMERICS.md 2.1 defines it for
// "run time against error": MSE and RMSE on linear HDR values, pbrt-v4's
// relative MSE, PSNR on the sRGB-encoded 8-bit-range image (peak 1), and
// LDR-FLIP. Non-finite pixels are counted and left out of every mean.

#include <cstdint>
#include <vector>

namespace whitted {

struct ErrorMetrics {
  double mse = 0, rmse = 0;
  double rel_mse = 0;  ///< mean (v - ref)^2 / (ref + 0.01)^2, pbrt's MRSE
  double psnr = 0;     ///< dB, on clamped sRGB-encoded values; +inf for identical images
  double flip_mean = 0, flip_median = 0, flip_q1 = 0, flip_q3 = 0;
  uint64_t nonfinite = 0;  ///< pixels with a NaN or Inf channel in the test image
};

/// Both images linear RGB, 3 floats per pixel, row-major, `width` x `height`.
ErrorMetrics error_metrics(const std::vector<float>& reference, const std::vector<float>& test,
                           int width, int height);

}  // namespace whitted
