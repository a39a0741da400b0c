#pragma once
// Comparing two images the way OpenImageIO's idiff does (its thresholds,
// decision order, report lines and exit codes; the numbers come from the same
// ImageBufAlgo::compare), plus relMSE and LDR-FLIP on linear values.

#include "image/flip.h"
#include "image/image_io.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace whitted {

/// idiff's options and defaults (`idiff --help`, OpenImageIO 2.4).
struct DiffThresholds {
  double fail = 1e-6;          ///< a pixel fails when a channel differs by more
  double fail_relative = 0.0;  ///< ... and by more than this relative difference
  double fail_percent = 0.0;   ///< share of failing pixels (%) still accepted
  double hard_fail = std::numeric_limits<double>::infinity();  ///< any pixel beyond: FAIL
  uint64_t allow_failures = 0;  ///< this many failing pixels pass, by any amount
  double warn = 1e-6, warn_relative = 0.0, warn_percent = 0.0;
  double hard_warn = std::numeric_limits<double>::infinity();
};

/// idiff's exit codes.
enum class DiffStatus { kPass = 0, kWarn = 1, kFail = 2, kSizeMismatch = 3, kFileError = 4 };

const char* status_word(DiffStatus s);  ///< PASS, WARNING, FAILURE, ...

struct DiffReport {
  DiffStatus status = DiffStatus::kPass;
  std::string message;  ///< why, for a size mismatch
  int width = 0, height = 0, channels = 0;
  // idiff's numbers: over every pixel and channel, on the values as stored.
  double mean_error = 0.0, rms_error = 0.0, psnr = 0.0, max_error = 0.0;
  int max_x = 0, max_y = 0, max_c = 0;
  std::vector<float> a_at_max, b_at_max;  ///< both pixels where the error is largest
  uint64_t nwarn = 0, nfail = 0, pixels = 0;
  uint64_t nan_a = 0, nan_b = 0;           ///< NaN values (pixel channels) in each image
  std::vector<uint64_t> nfail_by_channel;  ///< pixels whose channel c exceeds `fail`
  // Ours, on linear RGB (sRGB-encoded files are decoded first).
  double rel_mse = 0.0;  ///< pbrt's MRSE: mean (b - a)^2 / (a + 0.01)^2, a the reference
  FlipResult flip;       ///< LDR-FLIP with a as the reference; empty without RGB
};

/// Compares `b` against the reference `a` (idiff's image1 and image2).
/// Different width, height or channel count gives kSizeMismatch.
DiffReport diff_images(const ImageData& a, const ImageData& b, const DiffThresholds& t);

/// idiff's decision: allowfailures, then fail, then warn.
DiffStatus decide(const DiffReport& r, const DiffThresholds& t);

/// The report as idiff prints it (after its "Comparing" line), then our lines.
std::string format_report(const DiffReport& r, const DiffThresholds& t,
                          const std::vector<std::string>& channel_names);

/// Linear RGB (3 floats per pixel) of an image: the first three channels (grey
/// repeated), decoded from sRGB when the file stores encoded values.
std::vector<float> linear_rgb(const ImageData& img);

/// The per-pixel difference a - b (or |a - b| with `absolute`), times `scale`,
/// with a's channels; what idiff writes with -o.
std::vector<float> difference_image(const ImageData& a, const ImageData& b, bool absolute,
                                    float scale);

}  // namespace whitted
