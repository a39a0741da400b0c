#pragma once
// False-colour images of a scalar per pixel (the traversal-cost AOV), with a
// scale bar and its end values drawn in, so a picture alone can be read.

#include "render/film.h"

#include <vector>

namespace whitted {

/// Sequential map (black, purple, orange, pale yellow) of values in [0, max];
/// a bar along the bottom shows the scale from 0 to max, labelled.
Film cost_heatmap(const std::vector<float>& values, int width, int height);

/// The sequential map over the fixed range [0, 1] (FLIP error maps), so two
/// heatmaps can be compared by eye.
Film error_heatmap(const std::vector<float>& values, int width, int height);

/// Diverging map (blue for negative, white for 0, red for positive) of values
/// in [-m, m], m the largest magnitude; labelled like cost_heatmap.
Film difference_heatmap(const std::vector<float>& values, int width, int height);

/// sRGB-encoded [0,1] to linear (the films are linear; PNG output re-encodes).
float srgb_to_linear(float v);

}  // namespace whitted
