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

bool stop_requested(const RenderOptions& options) {
  return options.stop && options.stop->load(std::memory_order_relaxed);
}

/// Pixels [x0, x1) x [y0, y1) all finished in the render being resumed.
bool resumed(const RenderOptions& options, int w, int x0, int x1, int y0, int y1) {
  if (!options.resume_done) return false;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (!(*options.resume_done)[static_cast<size_t>(y) * w + x]) return false;
  return true;
}

/// Takes a resumed rectangle's pixels as they were and marks them done.
void copy_resumed(const RenderOptions& options, int x0, int x1, int y0, int y1,
                  RenderResult& result) {
  const int w = result.film.width;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      result.film.set(x, y, options.resume_film->at(x, y));
      result.done[static_cast<size_t>(y) * w + x] = 1;
    }
}

void mark_done(int w, int x0, int x1, int y0, int y1, RenderResult& result) {
  for (int y = y0; y < y1; ++y)
    std::fill_n(result.done.begin() + static_cast<ptrdiff_t>(static_cast<size_t>(y) * w + x0),
                x1 - x0, uint8_t{1});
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
  result.covered.assign(static_cast<size_t>(w) * h, 1);
  RenderResult::SurfaceAovs& aov = result.surface;
  if (options.surface_aovs) {
    const size_t n = static_cast<size_t>(w) * h;
    aov.depth.assign(n, kInfinity);
    aov.object.assign(n, -1.f);
    aov.normal.assign(n, Vec3(0.f));
    aov.position.assign(n, Vec3(0.f));
    aov.albedo.assign(n, Color(0.f));
  }
  // One sample's first hit into its pixel's AOVs (summed; divided once the pixel is done).
  auto add_sample = [&](uint64_t pixel, const FirstHit& f, int& hits) {
    if (!f.hit) return;
    ++hits;
    if (f.distance < aov.depth[pixel]) {
      aov.depth[pixel] = f.distance;
      aov.object[pixel] = static_cast<float>(f.object);
    }
    aov.normal[pixel] += f.normal;
    aov.albedo[pixel] += f.albedo;
    aov.position[pixel] += Vec3(DVec3(f.position) + scene.origin);
  };
  std::atomic<int> done{0};
  tbb::parallel_for(
      tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& range) {
        set_denormal_modes();
        for (int tile = range.begin(); tile != range.end(); ++tile) {
          RayCounters& counters = tile_counters[static_cast<size_t>(tile)];
          const int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
          const int x1 = std::min(x0 + ts, w), y1 = std::min(y0 + ts, h);
          // Resumed tiles are kept even when stopping: a render interrupted
          // again must not lose what the partial image already had.
          if (resumed(options, w, x0, x1, y0, y1)) {
            copy_resumed(options, x0, x1, y0, y1, result);
            int finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
            if (options.progress) options.progress(finished, tiles);
            continue;
          }
          if (stop_requested(options)) continue;
          bool abandoned = false;
          ShadowCache shadow_cache;    // a tile's pixels are neighbours: they share occluders
          FirstHit first[kMaxPacket];  // reset after each sample that fills one
          for (int y = y0; y < y1 && !abandoned; ++y) {
            abandoned = stop_requested(options);
            // Runs of up to kMaxPacket neighbouring pixels: their camera rays
            // (sample s of each) are intersected together where the structure
            // has a packet traversal (+26-33 % on camera rays, bench), then
            // shaded one by one in pixel order. The cost image traces alone.
            const int run = kCount ? 1 : kMaxPacket;
            for (int xr = x0; xr < x1 && !abandoned; xr += run) {
              const int n = std::min(run, x1 - xr);
              TraceContext ctx[kMaxPacket];
              Color sum[kMaxPacket];
              int aov_hits[kMaxPacket] = {};
              for (int i = 0; i < n; ++i) {
                ctx[i].shadow_cache = &shadow_cache;
                if (options.surface_aovs) ctx[i].first_hit = &first[i];
                sum[i] = Color(0.f);
              }
              auto sampled = [&](int i) {
                if (!options.surface_aovs) return;
                add_sample(static_cast<uint64_t>(y) * w + xr + i, first[i], aov_hits[i]);
                first[i] = FirstHit{};
              };
              for (int s = 0; s < sampler.spp(); ++s) {
                Ray rays[kMaxPacket];
                for (int i = 0; i < n; ++i) {
                  const uint64_t pixel = static_cast<uint64_t>(y) * w + xr + i;
                  const Vec2 off = sampler.sample(pixel, s);
                  rays[i] = scene.camera.generate((xr + i + off.x) / w, (y + off.y) / h, aspect);
                }
                if (kCount || n == 1) {
                  for (int i = 0; i < n; ++i) {
                    sum[i] += integrator.trace_camera(rays[i], ctx[i]);
                    sampled(i);
                  }
                  continue;
                }
                Hit hits[kMaxPacket];
                for (int i = 0; i < n; ++i) hits[i] = Hit{rays[i].tmax};
                const unsigned found =
                    intersector.intersect_packet(std::span(rays, static_cast<size_t>(n)),
                                                 std::span(hits, static_cast<size_t>(n)));
                for (int i = 0; i < n; ++i) {
                  sum[i] += integrator.shade_camera(rays[i], hits[i], found >> i & 1u, ctx[i]);
                  sampled(i);
                }
              }
              for (int i = 0; i < n; ++i) {
                const int x = xr + i;
                const uint64_t pixel = static_cast<uint64_t>(y) * w + x;
                result.film.set(x, y,
                                tile_nonfinite[static_cast<size_t>(tile)].checked(
                                    sum[i] * inv_spp, pixel, scene.settings.error_color));
                counters += ctx[i].counters;
                result.covered[pixel] = ctx[i].counters.camera_hits > 0;
                if (options.surface_aovs && aov_hits[i] > 0) {
                  const float inv = 1.f / static_cast<float>(aov_hits[i]);
                  const float len = glm::length(aov.normal[pixel]);
                  aov.normal[pixel] = len > 0.f ? aov.normal[pixel] / len : Vec3(0.f);
                  aov.albedo[pixel] *= inv;
                  aov.position[pixel] *= inv;
                }
                if (kCount) result.cost[pixel] = static_cast<float>(ctx[i].cost.cost()) * inv_spp;
              }
            }
          }
          if (abandoned) continue;
          mark_done(w, x0, x1, y0, y1, result);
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
      // Per row, not per task: TBB's split of rows into tasks varies from run
      // to run, and the cache-hit count in the stats must not.
      ShadowCache shadow_cache;
      if (stop_requested(options)) return;
      // A corner row is needed by the pixel rows above and below it.
      const bool needed = !resumed(options, w, 0, w, std::max(y - 1, 0), std::min(y + 1, h));
      for (int x = 0; x <= w && needed; ++x) {
        TraceContext ctx;
        ctx.shadow_cache = &shadow_cache;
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
  // Stopped while tracing corners: some are missing, so no pixel row may use them.
  const bool corners_complete = !stop_requested(options);
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 1), [&](const tbb::blocked_range<int>& r) {
    set_denormal_modes();
    AdaptivePixel lattice(depth);
    const double step = 1.0 / (lattice.side() - 1);
    for (int y = r.begin(); y != r.end(); ++y) {
      ShadowCache shadow_cache;
      RayCounters& counters = row_counters[static_cast<size_t>(h + 1 + y)];
      if (resumed(options, w, 0, w, y, y + 1)) {
        copy_resumed(options, 0, w, y, y + 1, result);
        if (depth > 0 && options.progress)
          options.progress(done.fetch_add(1, std::memory_order_relaxed) + 1, steps);
        continue;
      }
      if (!corners_complete || stop_requested(options)) continue;
      for (int x = 0; x < w; ++x) {
        const size_t a = y * cw + x, b = a + cw;
        TraceContext ctx;
        ctx.shadow_cache = &shadow_cache;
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
      mark_done(w, 0, w, y, y + 1, result);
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
                      .covered = {},
                      .surface = {},
                      .counters = {},
                      .plan = make_plan(scene, options.accel, options.plan),
                      .aa = options.aa,
                      .adaptive = options.adaptive,
                      .accel = {},
                      .nonfinite_pixels = 0,
                      .first_nonfinite_x = -1,
                      .first_nonfinite_y = -1,
                      .build_s = 0.0,
                      .render_s = 0.0,
                      .done = std::vector<uint8_t>(static_cast<size_t>(w) * h, 0),
                      .stopped = false,
                      .resumed_pixels = 0};
  result.adaptive.depth = std::clamp(result.adaptive.depth, 0, kMaxAaDepth);
  if ((options.resume_film || options.resume_done) &&
      !(options.resume_film && options.resume_done && options.resume_film->width == w &&
        options.resume_film->height == h && options.resume_done->size() == result.done.size()))
    throw InputError("resume: the partial image does not match the render's size");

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

  if (options.surface_aovs && options.aa == RenderOptions::Aa::kAdaptive)
    throw InputError("surface AOVs need uniform sampling (not --aa adaptive or --spd-sampling)");
  t0 = std::chrono::steady_clock::now();
  if (options.before_tiles) options.before_tiles();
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
  result.stopped = stop_requested(options) &&
                   std::find(result.done.begin(), result.done.end(), 0) != result.done.end();
  if (options.resume_done)
    for (size_t i = 0; i < result.done.size(); ++i)
      result.resumed_pixels += (*options.resume_done)[i] != 0;
  return result;
}

}  // namespace whitted
