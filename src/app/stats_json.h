#pragma once
// The machine-readable render statistics of DESIGN.md 3 (keys may be added, never renamed).

#include "render/renderer.h"

#include <string>

namespace whitted {

struct RenderTimes {
  double load_s = 0, build_s = 0, render_s = 0, total_s = 0;
};

std::string render_stats_json(const std::string& scene_path, const Scene& scene,
                              const RenderResult& result, const RenderTimes& times);

/// Mrays/s over all rays traced in the render phase.
double mrays_per_second(const RenderResult& result);

/// Writes text to path through a temporary file and a rename. Throws OutputError.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace whitted
