#pragma once
// Axis-aligned boxes and the conservative slab test of NUMERICS.md H6.

#include "core/math.h"
#include "core/ray.h"

#include <algorithm>

namespace whitted {

struct Aabb {
  Vec3 lo{kInfinity};
  Vec3 hi{-kInfinity};

  static Aabb of_point(Vec3 p) { return {p, p}; }
  bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void extend(Vec3 p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void extend(const Aabb& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  Vec3 centre() const { return 0.5f * (lo + hi); }
  Vec3 extent() const { return hi - lo; }
  float half_area() const {
    if (empty()) return 0.f;
    Vec3 e = extent();
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
  bool finite() const { return is_finite(lo) && is_finite(hi); }
};

/// Precomputed per-ray data for box tests (Williams et al. 2005): 1/d keeps the
/// sign of a -0 component, so axis-parallel rays need no special case.
struct RayBoxData {
  Vec3 org;
  Vec3 inv_dir;
  explicit RayBoxData(const Ray& r)
      : org(r.org), inv_dir(1.f / r.dir.x, 1.f / r.dir.y, 1.f / r.dir.z) {}
};

/// Slab test over [tmin, tmax]. Conservative: the far distance is scaled by
/// 1 + 2 gamma(3) (pbrt-v4, Ize 2013) so rounding never culls a box the ray
/// touches; a NaN slab (origin on a plane with d = +-0) leaves the interval
/// unchanged instead of rejecting. Returns the entry distance or +inf.
inline float intersect_box(const Aabb& b, const RayBoxData& r, float tmin, float tmax) {
  constexpr float kFarScale = 1.f + 2.f * gamma(3);
  for (int a = 0; a < 3; ++a) {
    float t0 = (b.lo[a] - r.org[a]) * r.inv_dir[a];
    float t1 = (b.hi[a] - r.org[a]) * r.inv_dir[a];
    // NaN only when d = 0 and the origin lies on a slab plane: the ray runs
    // inside that slab's boundary, so the slab does not constrain it.
    if (t0 != t0 || t1 != t1) continue;
    if (t0 > t1) std::swap(t0, t1);
    t1 *= kFarScale;
    tmin = t0 > tmin ? t0 : tmin;
    tmax = t1 < tmax ? t1 : tmax;
    if (tmin > tmax) return kInfinity;
  }
  return tmin;
}

}  // namespace whitted
