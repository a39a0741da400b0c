#include "lab/bench.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <pmmintrin.h>
#include <xmmintrin.h>
#include <algorithm>
#include <atomic>
#include <chrono>

namespace whitted {

namespace {

using Clock = std::chrono::steady_clock;

struct Counted {
  uint64_t hits = 0;
  TraversalStats stats;
};

/// The camera (and secondary) rays again, traced kMaxPacket consecutive rays
/// (neighbours in a row of a tile, and their reflections) at a time where the
/// structure can (SceneIntersector::intersect_packet).
constexpr const char* kCameraPackets = "camera_packets";
constexpr const char* kSecondaryPackets = "secondary_packets";

/// Traces every stride-th ray of `set`; returns the hit (or occluded) count.
template <bool kCount>
Counted trace(const SceneIntersector& is, const RaySet& set, size_t stride) {
  const size_t n = (set.rays.size() + stride - 1) / stride;
  if (!kCount && set.name.ends_with("_packets") && stride == 1)
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, (n + kMaxPacket - 1) / kMaxPacket, 128), Counted{},
        [&](const tbb::blocked_range<size_t>& r, Counted acc) {
          _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
          _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
          for (size_t p = r.begin(); p != r.end(); ++p) {
            const size_t first = p * kMaxPacket, count = std::min<size_t>(kMaxPacket, n - first);
            Hit hits[kMaxPacket];
            for (size_t i = 0; i < count; ++i) hits[i] = Hit{set.rays[first + i].tmax};
            acc.hits += static_cast<uint64_t>(__builtin_popcount(is.intersect_packet(
                std::span(set.rays).subspan(first, count), std::span(hits, count))));
          }
          return acc;
        },
        [](Counted a, const Counted& b) {
          a.hits += b.hits;
          return a;
        });
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, n, 1024), Counted{},
      [&](const tbb::blocked_range<size_t>& r, Counted acc) {
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        for (size_t k = r.begin(); k != r.end(); ++k) {
          const Ray& ray = set.rays[k * stride];
          bool hit;
          if (set.any_hit) {
            if constexpr (kCount)
              hit = is.occluded(ray, acc.stats);
            else
              hit = is.occluded(ray);
          } else {
            Hit h{ray.tmax};
            if constexpr (kCount)
              hit = is.intersect(ray, h, acc.stats);
            else
              hit = is.intersect(ray, h);
          }
          acc.hits += hit;
        }
        return acc;
      },
      [](Counted a, const Counted& b) {
        a.hits += b.hits;
        a.stats += b.stats;
        return a;
      });
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

BenchResult run_bench(const Scene& scene, const std::vector<std::string>& accels,
                      const BenchOptions& opt) {
  BenchResult result;
  result.scene = scene.path;
  result.rays = opt.rays;
  tbb::task_arena arena(opt.threads > 0 ? opt.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
    std::vector<RaySet> sets(4);
    if (opt.rays == "standard")
      sets[0] = standard_camera_rays(scene, opt.size);
    else
      sets[0] = scene_camera_rays(scene, scene.image.width, scene.image.height);
    {
      // BENCH_RAYS.md builds the shadow rays from the hits of Embree's HIGH-quality scene.
      AccelOptions high;
      high.set("embree", "quality", "high");
      const SceneIntersector reference(scene.geometry,
                                       build_accelerator("embree", scene.geometry, high));
      rays_from_hits(scene, reference, sets[0], sets[1], sets[2]);
    }
    // BENCH_RAYS.md's reference counts are for one million incoherent rays.
    sets[3] = random_rays(
        scene, opt.rays == "standard" && opt.size == 1024 ? 1000000 : sets[0].rays.size());
    sets.push_back(sets[0]);
    sets.back().name = kCameraPackets;
    sets.push_back(sets[2]);
    sets.back().name = kSecondaryPackets;
    for (const RaySet& s : sets) result.ray_counts[s.name] = s.rays.size();

    std::vector<SceneIntersector> intersectors;
    for (const std::string& name : accels) {
      BenchRow row;
      row.accel = name;
      std::vector<double> build_ms;
      for (int rep = 0; rep < 3; ++rep) {
        auto t0 = Clock::now();
        Accelerator a = build_accelerator(name, scene.geometry, opt.accel_options);
        build_ms.push_back(ms_since(t0));
        if (rep == 2) {
          intersectors.emplace_back(scene.geometry, std::move(a));
          row.build = intersectors.back().stats();
        }
      }
      row.build_ms_median = median(build_ms);
      row.build_ms_min = *std::min_element(build_ms.begin(), build_ms.end());
      if (name == EmbreeAccel::kName) {
        AccelOptions medium = opt.accel_options;
        medium.set("embree", "quality", "medium");
        std::vector<double> ms;
        for (int rep = 0; rep < 3; ++rep) {
          auto t0 = Clock::now();
          Accelerator a = build_accelerator(name, scene.geometry, medium);
          ms.push_back(ms_since(t0));
        }
        row.embree_medium_build_ms = median(ms);
      }
      const double cost =
          double(sets[0].rays.size()) * std::max(1u, scene.geometry.bounded_count());
      row.stride = name == ListAccel::kName && cost > opt.list_test_budget
                       ? static_cast<size_t>(std::ceil(cost / opt.list_test_budget))
                       : 1;
      result.rows.push_back(std::move(row));
    }

    // One warm-up pass, then timed passes interleaved across structures and ray kinds.
    std::vector<std::vector<std::vector<double>>> times(
        accels.size(), std::vector<std::vector<double>>(sets.size()));
    for (int rep = -1; rep < opt.repetitions; ++rep)
      for (size_t a = 0; a < accels.size(); ++a)
        for (size_t k = 0; k < sets.size(); ++k) {
          auto t0 = Clock::now();
          Counted c = trace<false>(intersectors[a], sets[k], result.rows[a].stride);
          const double s = ms_since(t0) * 1e-3;
          if (rep >= 0) times[a][k].push_back(s);
          result.rows[a].kinds[sets[k].name].hits = c.hits;
        }
    for (size_t a = 0; a < accels.size(); ++a)
      for (size_t k = 0; k < sets.size(); ++k) {
        KindTiming& kt = result.rows[a].kinds[sets[k].name];
        kt.median_s = median(times[a][k]);
        kt.min_s = *std::min_element(times[a][k].begin(), times[a][k].end());
        kt.rays = (sets[k].rays.size() + result.rows[a].stride - 1) / result.rows[a].stride;
        Counted c = trace<true>(intersectors[a], sets[k], result.rows[a].stride);
        kt.nodes_per_ray = kt.rays ? double(c.stats.nodes) / kt.rays : 0;
        kt.tests_per_ray = kt.rays ? double(c.stats.tests) / kt.rays : 0;
      }
  });
  return result;
}

}  // namespace whitted
