#pragma once
// Spawning secondary rays without self-intersection (pbrt-v4 OffsetRayOrigin):
// the origin moves off the surface by the hit point's own error bound, so the
// offset scales with the scene instead of being a fixed epsilon (NUMERICS.md H1).

#include "core/math.h"

namespace whitted {

/// Origin for a ray leaving point p (error bound `err`, geometric normal n)
/// in direction w: pushed to w's side of the surface, then one more ulp away.
inline Vec3 offset_ray_origin(Vec3 p, Vec3 err, Vec3 n, Vec3 w) {
  float d = glm::dot(abs(n), err);
  Vec3 offset = d * n;
  if (glm::dot(w, n) < 0.f) offset = -offset;
  Vec3 po = p + offset;
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0.f)
      po[i] = next_float_up(po[i]);
    else if (offset[i] < 0.f)
      po[i] = next_float_down(po[i]);
  }
  return po;
}

}  // namespace whitted
