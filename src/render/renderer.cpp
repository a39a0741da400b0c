#include "render/renderer.h"

#include "accel/accelerator.h"
#include "render/sampler.h"
#include "render/whitted_integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <pmmintrin.h>
#include <xmmintrin.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>

namespace whitted {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Flush-to-zero and denormals-are-zero, set alike in every worker for every
/// structure (BENCH_RAYS.md): denormal arithmetic is slow and must not skew comparisons.
void set_denormal_modes() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

/// One sample's share of a pixel, the ray cone that picks texture MIP levels:
/// an angle for perspective cameras, a width for orthographic ones.
float sample_spread(const Scene& scene, int samples_per_pixel) {
  const float per_sample = 1.f / std::sqrt(static_cast<float>(samples_per_pixel));
  const float rows = static_cast<float>(scene.image.height);
  if (scene.camera.type == CameraType::kPerspective)
    return 2.f * std::tan(static_cast<float>(scene.camera.fov_y_deg * kPi / 360.0)) / rows *
           per_sample;
  return scene.camera.ortho_height / rows * per_sample;
}

/// Non-finite pixels of one tile or row: counted, the first one kept, and the
/// pixel replaced, so NaN never reaches the film silently (merged in order,
/// the result does not depend on the thread count).
struct NonFinite {
  uint64_t count = 0;
  uint64_t first = UINT64_MAX;  ///< row-major pixel index
  Color checked(Color c, uint64_t pixel, Color error_color) {
    if (is_finite(c)) [[likely]]
      return c;
    ++count;
    first = std::min(first, pixel);
    return error_color;
  }
};

void merge(const std::vector<NonFinite>& parts, int width, RenderResult& result) {
  uint64_t first = UINT64_MAX;
  for (const NonFinite& p : parts) {
    result.nonfinite_pixels += p.count;
    first = std::min(first, p.first);
  }
  if (first != UINT64_MAX) {
    result.first_nonfinite_x = static_cast<int>(first % static_cast<uint64_t>(width));
    result.first_nonfinite_y = static_cast<int>(first / static_cast<uint64_t>(width));
  }
}

template <bool kCount>
void render_tiles(const Scene& scene, const RenderOptions& options,
                  const SceneIntersector& intersector, const TextureSampler* textures,
                  RenderResult& result) {
  const int w = scene.image.width, h = scene.image.height;
  const PixelSampler sampler(scene.settings.spp, options.seed);
  const WhittedIntegrator<kCount> integrator(scene, intersector, result.plan, textures,
                                             sample_spread(scene, sampler.spp()));
  const int ts = options.tile_size;
  const int tiles_x = (w + ts - 1) / ts, tiles_y = (h + ts - 1) / ts;
  const int tiles = tiles_x * tiles_y;
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  const float inv_spp = 1.f / static_cast<float>(sampler.spp());
  std::vector<RayCounters> tile_counters(static_cast<size_t>(tiles));
  std::vector<NonFinite> tile_nonfinite(static_cast<size_t>(tiles));
  if (kCount) result.cost.assign(static_cast<size_t>(w) * h, 0.f);
  std::atomic<int> done{0};
  tbb::parallel_for(
      tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& range) {
        set_denormal_modes();
        for (int tile = range.begin(); tile != range.end(); ++tile) {
          RayCounters& counters = tile_counters[static_cast<size_t>(tile)];
          const int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
          for (int y = y0; y < std::min(y0 + ts, h); ++y) {
            for (int x = x0; x < std::min(x0 + ts, w); ++x) {
              const uint64_t pixel = static_cast<uint64_t>(y) * w + x;
              TraceContext ctx;
              Color sum(0.f);
              for (int s = 0; s < sampler.spp(); ++s) {
                Vec2 off = sampler.sample(pixel, s);
                Ray ray = scene.camera.generate((x + off.x) / w, (y + off.y) / h, aspect);
                sum += integrator.trace_camera(ray, ctx);
              }
              result.film.set(x, y,
                              tile_nonfinite[static_cast<size_t>(tile)].checked(
                                  sum * inv_spp, pixel, scene.settings.error_color));
              counters += ctx.counters;
              if (kCount) result.cost[pixel] = static_cast<float>(ctx.cost.cost()) * inv_spp;
            }
          }
          int finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
          if (options.progress) options.progress(finished, tiles);
        }
      });
  for (const RayCounters& c : tile_counters) result.counters += c;
  merge(tile_nonfinite, w, result);
}

/// Adaptive supersampling (adaptive_sampler.h) and, at depth 0, the SPD's
/// sampling (../shared/scenes/spd/README.md): one ray per pixel corner, traced
/// once however many pixels share it, then each pixel refined on its own
/// lattice. Rows in parallel; every value is a pure function of its position.
template <bool kCount>
void render_adaptive(const Scene& scene, const RenderOptions& options,
                     const SceneIntersector& intersector, const TextureSampler* textures,
                     RenderResult& result) {
  const int w = scene.image.width, h = scene.image.height;
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  const WhittedIntegrator<kCount> integrator(scene, intersector, result.plan, textures,
                                             sample_spread(scene, 1));
  const size_t cw = static_cast<size_t>(w) + 1;
  std::vector<Color> corners(cw * (static_cast<size_t>(h) + 1));
  std::vector<float> corner_cost(kCount ? corners.size() : 0);
  std::vector<RayCounters> row_counters(static_cast<size_t>(2 * h) + 1);
  std::vector<NonFinite> row_nonfinite(static_cast<size_t>(h));
  const int depth = std::clamp(options.adaptive.depth, 0, kMaxAaDepth);
  std::atomic<int> done{0};
  const int steps = depth > 0 ? 2 * h + 1 : h + 1;  // progress: corner rows, then pixel rows
  tbb::parallel_for(tbb::blocked_range<int>(0, h + 1, 1), [&](const tbb::blocked_range<int>& r) {
    set_denormal_modes();
    for (int y = r.begin(); y != r.end(); ++y) {
      for (int x = 0; x <= w; ++x) {
        TraceContext ctx;
        const Ray ray =
            scene.camera.generate(static_cast<float>(x) / w, static_cast<float>(y) / h, aspect);
        corners[y * cw + x] = integrator.trace_camera(ray, ctx);
        row_counters[static_cast<size_t>(y)] += ctx.counters;
        if (kCount) corner_cost[y * cw + x] = static_cast<float>(ctx.cost.cost());
      }
      const int finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (options.progress) options.progress(finished, steps);
    }
  });
  if (kCount) result.cost.assign(static_cast<size_t>(w) * h, 0.f);
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 1), [&](const tbb::blocked_range<int>& r) {
    set_denormal_modes();
    AdaptivePixel lattice(depth);
    const double step = 1.0 / (lattice.side() - 1);
    for (int y = r.begin(); y != r.end(); ++y) {
      RayCounters& counters = row_counters[static_cast<size_t>(h + 1 + y)];
      for (int x = 0; x < w; ++x) {
        const size_t a = y * cw + x, b = a + cw;
        TraceContext ctx;
        const Color c = lattice.resolve(corners[a], corners[a + 1], corners[b], corners[b + 1],
                                        options.adaptive.threshold, [&](int i, int j) {
                                          const Ray ray = scene.camera.generate(
                                              static_cast<float>((x + i * step) / w),
                                              static_cast<float>((y + j * step) / h), aspect);
                                          return integrator.trace_camera(ray, ctx);
                                        });
        result.film.set(x, y,
                        row_nonfinite[static_cast<size_t>(y)].checked(
                            c, static_cast<uint64_t>(y) * w + x, scene.settings.error_color));
        counters += ctx.counters;
        if (kCount)
          result.cost[static_cast<size_t>(y) * w + x] =
              0.25f * (corner_cost[a] + corner_cost[a + 1] + corner_cost[b] + corner_cost[b + 1]) +
              static_cast<float>(ctx.cost.cost());
      }
      if (depth > 0) {
        const int finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
        if (options.progress) options.progress(finished, steps);
      }
    }
  });
  for (const RayCounters& c : row_counters) result.counters += c;
  merge(row_nonfinite, w, result);
}

}  // namespace

RenderResult render(const Scene& scene, const RenderOptions& options) {
  const int w = scene.image.width, h = scene.image.height;
  RenderResult result{.film = Film(w, h),
                      .cost = {},
                      .counters = {},
                      .plan = make_plan(scene, options.accel, options.plan),
                      .aa = options.aa,
                      .adaptive = options.adaptive,
                      .accel = {}};
  result.adaptive.depth = std::clamp(result.adaptive.depth, 0, kMaxAaDepth);

  // Textures are opened only for scenes that use them, before any work is done.
  std::unique_ptr<TextureSampler> textures;
  if (!scene.textures.empty()) textures = std::make_unique<TextureSampler>(scene);

  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  auto t0 = std::chrono::steady_clock::now();
  SceneIntersector intersector(scene.geometry, Accelerator{});
  arena.execute([&] {
    set_denormal_modes();
    intersector = SceneIntersector(
        scene.geometry,
        build_accelerator(result.plan.accel, scene.geometry, options.accel_options));
  });
  result.build_s = seconds_since(t0);
  result.accel = intersector.stats();

  t0 = std::chrono::steady_clock::now();
  arena.execute([&] {
    const bool adaptive = options.aa == RenderOptions::Aa::kAdaptive;
    if (adaptive && options.cost)
      render_adaptive<true>(scene, options, intersector, textures.get(), result);
    else if (adaptive)
      render_adaptive<false>(scene, options, intersector, textures.get(), result);
    else if (options.cost)
      render_tiles<true>(scene, options, intersector, textures.get(), result);
    else
      render_tiles<false>(scene, options, intersector, textures.get(), result);
  });
  result.render_s = seconds_since(t0);
  return result;
}

}  // namespace whitted
