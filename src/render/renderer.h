#pragma once
// Renders a scene into a film: tiles in parallel (oneTBB), every pixel a pure
// function of (scene, options, pixel), so any thread count gives the same bytes.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "render/film.h"
#include "render/plan.h"
#include "render/ray_counters.h"
#include "scene/scene.h"

#include <functional>
#include <string>

namespace whitted {

struct RenderOptions {
  std::string accel = "bvh";
  AccelOptions accel_options;
  /// Also record each pixel's traversal cost (nodes visited + primitive tests
  /// over all rays of its samples' trees, averaged over samples): the cost image.
  bool cost = false;
  int threads = 0;  ///< 0: all hardware threads
  uint64_t seed = 0;
  int tile_size = 16;
  /// The SPD's sampling: (w+1) x (h+1) rays through the pixel corners, each
  /// pixel the average of its four, shared with its neighbours (spp ignored).
  bool corner_sampling = false;
  /// Called with (tiles done, tiles total) from worker threads, at most once per tile.
  std::function<void(int, int)> progress;
};

struct RenderResult {
  Film film;
  std::vector<float> cost;  ///< per pixel, row-major; empty unless options.cost
  RayCounters counters;
  RenderPlan plan;
  AccelStats accel;
  double build_s = 0.0;
  double render_s = 0.0;
};

/// Renders `scene` with its own settings and image size (apply overrides to the
/// scene first). Throws InputError for an unknown accelerator.
RenderResult render(const Scene& scene, const RenderOptions& options);

}  // namespace whitted
