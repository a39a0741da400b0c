#pragma once
// `whitted bench`: build time, memory and Mrays/s per structure over identical
// ray sets, with nodes visited and primitive tests per ray from a separate
// counting pass (so counting never slows the timed one).

#include "accel/accelerator.h"
#include "lab/ray_sets.h"

#include <map>
#include <string>
#include <vector>

namespace whitted {

struct BenchOptions {
  std::string rays = "standard";  ///< standard (BENCH_RAYS.md) or camera (the scene's own camera)
  int size = 1024;                ///< camera rays per side for "standard"
  int repetitions = 5;            ///< timed passes after one warm-up, interleaved across structures
  int threads = 0;
  AccelOptions accel_options;
  /// Brute force is traced on an evenly strided subset when rays x primitives exceeds this.
  double list_test_budget = 2e9;
};

struct KindTiming {
  double median_s = 0, min_s = 0;
  size_t rays = 0;    ///< rays traced per pass (after striding)
  uint64_t hits = 0;  ///< hits (occluded for shadow rays)
  double nodes_per_ray = 0, tests_per_ray = 0;
  double mrays_per_s() const { return median_s > 0 ? rays / median_s * 1e-6 : 0; }
};

struct BenchRow {
  std::string accel;
  AccelStats build;
  double build_ms_median = 0, build_ms_min = 0;
  double embree_medium_build_ms = 0;  ///< Embree rows: MEDIUM quality build, for build comparisons
  size_t stride = 1;
  std::map<std::string, KindTiming> kinds;  ///< camera, shadow, secondary, random
};

struct BenchResult {
  std::string scene;
  std::string rays;
  std::map<std::string, size_t> ray_counts;
  std::vector<BenchRow> rows;
};

BenchResult run_bench(const Scene& scene, const std::vector<std::string>& accels,
                      const BenchOptions& options);

}  // namespace whitted
