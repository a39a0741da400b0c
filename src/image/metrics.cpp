#include "image/metrics.h"

#include "image/flip.h"
#include "image/image_io.h"

#include <cmath>
#include <limits>

namespace whitted {

ErrorMetrics error_metrics(const std::vector<float>& reference, const std::vector<float>& test,
                           int width, int height) {
  ErrorMetrics m;
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  std::vector<float> clean = test;  // FLIP's input: non-finite pixels replaced by the reference
  double se = 0, rse = 0, se_srgb = 0;
  size_t counted = 0;
  for (size_t i = 0; i < pixels; ++i) {
    const size_t k = 3 * i;
    if (!std::isfinite(test[k]) || !std::isfinite(test[k + 1]) || !std::isfinite(test[k + 2])) {
      ++m.nonfinite;
      for (size_t c = 0; c < 3; ++c) clean[k + c] = reference[k + c];
      continue;
    }
    ++counted;
    for (size_t c = 0; c < 3; ++c) {
      const double r = reference[k + c], v = test[k + c];
      se += (v - r) * (v - r);
      rse += (v - r) * (v - r) / ((r + 0.01) * (r + 0.01));
      const double e = double(linear_to_srgb(test[k + c])) - linear_to_srgb(reference[k + c]);
      se_srgb += e * e;
    }
  }
  const double n = 3.0 * double(counted);
  if (n > 0) {
    m.mse = se / n;
    m.rmse = std::sqrt(m.mse);
    m.rel_mse = rse / n;
    const double mse_srgb = se_srgb / n;
    m.psnr =
        mse_srgb > 0 ? 10.0 * std::log10(1.0 / mse_srgb) : std::numeric_limits<double>::infinity();
  }
  const FlipResult f = ldr_flip(reference, clean, width, height);
  m.flip_mean = f.mean;
  m.flip_median = f.weighted_median;
  m.flip_q1 = f.weighted_q1;
  m.flip_q3 = f.weighted_q3;
  return m;
}

}  // namespace whitted
