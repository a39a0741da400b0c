#pragma once
// The four query verbs every in-house structure offers, written once over its
// `traverse<kAnyHit, kCount>(ray, hit, stats)` (madmann91/bvh's one traversal
// with `IsAnyHit`): closest hit, any hit with early exit, and their counting
// twins, which the plain render path never instantiates.

#include "accel/traversal_stats.h"
#include "core/ray.h"
#include "geometry/hit.h"

namespace whitted {

template <class Derived>
class TraversalVerbs {
 public:
  /// Closest hit in [ray.tmin, hit.t]; `hit.t` starts at ray.tmax.
  bool intersect(const Ray& ray, Hit& hit) const {
    if (!is_traceable(ray)) return false;
    return self().template traverse<false, false>(ray, hit, nullptr);
  }
  /// Any hit in (ray.tmin, ray.tmax): stops at the first one (shadow rays).
  bool occluded(const Ray& ray) const {
    if (!is_traceable(ray)) return false;
    Hit h{ray.tmax};
    return self().template traverse<true, false>(ray, h, nullptr);
  }
  /// occluded(), also naming the primitive found (a shadow cache's next guess).
  bool occluded_by(const Ray& ray, uint32_t& occluder) const {
    if (!is_traceable(ray)) return false;
    Hit h{ray.tmax};
    const bool hit = self().template traverse<true, false>(ray, h, nullptr);
    if (hit) occluder = h.prim;
    return hit;
  }
  bool intersect(const Ray& ray, Hit& hit, TraversalStats& stats) const {
    if (!is_traceable(ray)) return false;
    return self().template traverse<false, true>(ray, hit, &stats);
  }
  bool occluded(const Ray& ray, TraversalStats& stats) const {
    if (!is_traceable(ray)) return false;
    Hit h{ray.tmax};
    return self().template traverse<true, true>(ray, h, &stats);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace whitted
