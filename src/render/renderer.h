#pragma once
// Renders a scene into a film: tiles in parallel (oneTBB), every pixel a pure
// function of (scene, options, pixel), so any thread count gives the same bytes.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "accel/default_accelerator.h"
#include "render/adaptive_sampler.h"
#include "render/film.h"
#include "render/plan.h"
#include "render/ray_counters.h"
#include "scene/scene.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

namespace whitted {

struct RenderOptions {
  std::string accel = default_accelerator();
  AccelOptions accel_options;
  /// Also record each pixel's traversal cost (nodes visited + primitive tests
  /// over all rays of its samples' trees, averaged over samples; adaptive: a
  /// quarter of each corner's plus all of the pixel's own samples'): the cost image.
  bool cost = false;
  /// Also record the first surface each camera sample shades (uniform sampling
  /// only): RenderResult::surface_aovs.
  bool surface_aovs = false;
  int threads = 0;  ///< 0: all hardware threads
  uint64_t seed = 0;
  int tile_size = 16;
  /// uniform: the scene's spp, stratified (1: the pixel centre). adaptive:
  /// POV-Ray's method 2 from the (w+1) x (h+1) pixel-corner rays (spp ignored);
  /// at depth 0 that is the SPD's sampling, each pixel the mean of its corners.
  enum class Aa : uint8_t { kUniform, kAdaptive };
  Aa aa = Aa::kUniform;
  AdaptiveAa adaptive;
  /// The RenderPlan's skips that may apply (all, unless measuring one).
  PlanSwitches plan;
  /// Called with (tiles done, tiles total) from worker threads, at most once per tile.
  std::function<void(int, int)> progress;
  /// Set (by a signal handler) to stop early: no new tile or row is started and
  /// one in progress is abandoned at its next pixel row; RenderResult::done says
  /// which pixels are finished.
  const std::atomic<bool>* stop = nullptr;
  /// Called once textures are decoded and the structure is built, just before
  /// the first tile: where an interruption turns from "exit now" into "stop
  /// after this row" (app/interrupt.h).
  std::function<void()> before_tiles;
  /// Continuing an interrupted render: pixels with resume_done[i] != 0 are taken
  /// from resume_film and the tiles (adaptive: rows) made only of them are not
  /// traced. Every pixel is a pure function of (scene, options, pixel), so the
  /// result equals an uninterrupted render's.
  const Film* resume_film = nullptr;
  const std::vector<uint8_t>* resume_done = nullptr;
};

struct RenderResult {
  Film film;
  std::vector<float> cost;  ///< per pixel, row-major; empty unless options.cost
  /// Per pixel, row-major: 1 where a camera ray hit something. Uniform sampling
  /// only (empty for adaptive); resumed pixels count as covered.
  std::vector<uint8_t> covered;
  /// With options.surface_aovs, per pixel over the samples that hit something:
  /// the nearest distance (+inf for none) and the object there (-1 for none),
  /// and the mean shading normal, base colour and world position.
  struct SurfaceAovs {
    std::vector<float> depth, object;
    std::vector<Vec3> normal, position;
    std::vector<Color> albedo;
  } surface;
  RayCounters counters;
  RenderPlan plan;
  RenderOptions::Aa aa = RenderOptions::Aa::kUniform;  ///< the sampling used
  AdaptiveAa adaptive;                                 ///< its settings, when adaptive
  AccelStats accel;
  /// Pixels whose radiance came out NaN or infinite (written as the scene's
  /// error colour instead), and the first of them in row-major order.
  uint64_t nonfinite_pixels = 0;
  int first_nonfinite_x = -1, first_nonfinite_y = -1;
  double build_s = 0.0;
  double render_s = 0.0;
  /// Per pixel, row-major: 1 when the film holds its final value (traced now or resumed).
  std::vector<uint8_t> done;
  bool stopped = false;         ///< options.stop was seen: some pixels may be missing
  uint64_t resumed_pixels = 0;  ///< taken from options.resume_film
};

/// Renders `scene` with its own settings and image size (apply overrides to the
/// scene first). Throws InputError for an unknown accelerator.
RenderResult render(const Scene& scene, const RenderOptions& options);

}  // namespace whitted
