#pragma once
// Rays traced by kind; summed per tile and once per render, so counting needs
// no atomics in the hot loop.

#include "core/ray.h"

#include <array>
#include <cstdint>

namespace whitted {

struct RayCounters {
  std::array<uint64_t, static_cast<size_t>(RayKind::kCount)> rays{};
  uint64_t camera_hits = 0;
  uint64_t shadow_cache_hits = 0;  ///< shadow rays answered by their light's last occluder
  int deepest = 0;                 ///< the largest depth any traced ray had (camera rays: 1)
  uint64_t samples_cut = 0;        ///< camera samples whose ray tree met the ray budget
  /// Medium surfaces: queries for a coincident second surface, and surfaces
  /// that were no interface (a lower-priority medium inside a higher one).
  uint64_t interface_queries = 0;
  uint64_t false_hits = 0;

  void count(RayKind k) { ++rays[static_cast<size_t>(k)]; }
  void reached(int depth) { deepest = depth > deepest ? depth : deepest; }
  uint64_t of(RayKind k) const { return rays[static_cast<size_t>(k)]; }
  uint64_t total() const {
    uint64_t t = 0;
    for (uint64_t r : rays) t += r;
    return t;
  }
  RayCounters& operator+=(const RayCounters& o) {
    for (size_t i = 0; i < rays.size(); ++i) rays[i] += o.rays[i];
    camera_hits += o.camera_hits;
    shadow_cache_hits += o.shadow_cache_hits;
    samples_cut += o.samples_cut;
    interface_queries += o.interface_queries;
    false_hits += o.false_hits;
    reached(o.deepest);
    return *this;
  }
};

}  // namespace whitted
