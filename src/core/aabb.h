#pragma once
// Axis-aligned boxes and the conservative slab test of NUMERICS.md H6.

#include "core/math.h"
#include "core/prepared_ray.h"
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

/// The conservative factor of pbrt-v4 and Ize (2013): a box distance computed in
/// float can be short by rounding, so far bounds are stretched by 1 + 2 gamma(3),
/// and traversals keep boxes whose entry lies within it of the current hit.
inline constexpr float kConservativeSlack = 1.f + 2.f * gamma(3);

/// Slab test over [tmin, tmax] (Williams et al. 2005): the signs of the
/// reciprocal direction pick each axis' near and far planes, so -0 needs no
/// special case. Conservative: the far distance is scaled by 1 + 2 gamma(3)
/// (pbrt-v4, Ize 2013) so rounding never culls a box the ray touches. A NaN slab
/// (origin exactly on a plane with d = +-0: 0 x inf) leaves the interval
/// unchanged, because the comparisons are written so NaN loses them.
/// Returns the entry distance, or +inf for a miss.
inline float intersect_box(const Aabb& b, const PreparedRay& r, float tmin, float tmax) {
  const Vec3& o = r.ray.org;
  const float nx = ((r.neg[0] ? b.hi.x : b.lo.x) - o.x) * r.inv_dir.x;
  const float fx = ((r.neg[0] ? b.lo.x : b.hi.x) - o.x) * r.inv_dir.x;
  const float ny = ((r.neg[1] ? b.hi.y : b.lo.y) - o.y) * r.inv_dir.y;
  const float fy = ((r.neg[1] ? b.lo.y : b.hi.y) - o.y) * r.inv_dir.y;
  const float nz = ((r.neg[2] ? b.hi.z : b.lo.z) - o.z) * r.inv_dir.z;
  const float fz = ((r.neg[2] ? b.lo.z : b.hi.z) - o.z) * r.inv_dir.z;
  tmin = nx > tmin ? nx : tmin;
  tmin = ny > tmin ? ny : tmin;
  tmin = nz > tmin ? nz : tmin;
  float far = tmax;
  far = fx < far ? fx : far;
  far = fy < far ? fy : far;
  far = fz < far ? fz : far;
  // Scaling only the slabs' own far bounds (not the caller's tmax) keeps the
  // factor where the rounding is; far == tmax needs no slack.
  if (far != tmax) far *= kConservativeSlack;
  return tmin <= far ? tmin : kInfinity;
}

}  // namespace whitted
