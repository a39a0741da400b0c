#pragma once
// LDR-FLIP, implemented from the paper: Andersson, Nilsson, Akenine-Möller,
// Oskarsson, Åström and Fairchild, "FLIP: A Difference Evaluator for
// Alternating Images", HPG 2020. Per pixel, a colour difference of the two
// images as a viewer sees them (contrast-sensitivity filtered, Hunt-adjusted
// L*a*b*, HyAB distance) is raised to a power that grows with the difference
// of their edges and points. The result is in [0, 1]; 0 means identical.

#include <vector>

namespace whitted {

/// Pixels per degree of the paper's default viewer: 0.7 m from a 0.7 m wide
/// 3840-pixel screen, i.e. 3840 pi / 180.
inline constexpr double kFlipDefaultPpd = 67.02064327658226;

struct FlipResult {
  int width = 0, height = 0;
  std::vector<float> error;  ///< per pixel, row-major
  double mean = 0.0;
  double weighted_median = 0.0, weighted_q1 = 0.0, weighted_q3 = 0.0;
  double min = 0.0, max = 0.0;
};

/// LDR-FLIP of `test` against `reference`, both linear RGB (3 floats per
/// pixel, row-major, clamped to [0, 1] here). Borders repeat the edge pixel.
FlipResult ldr_flip(const std::vector<float>& reference, const std::vector<float>& test, int width,
                    int height, double ppd = kFlipDefaultPpd);

/// The FLIP tool's pooled percentile, where each value weighs as much as it is
/// large: the first value (ascending) at which the running sum, including it,
/// exceeds p times the total; 0 when every value is 0.
double flip_weighted_percentile(std::vector<float> values, double p);

}  // namespace whitted
