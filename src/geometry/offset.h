#pragma once
// Spawning secondary rays without self-intersection (pbrt-v4 OffsetRayOrigin):
// the origin moves off the surface by the hit point's own error bound, so the
// offset scales with the scene instead of being a fixed epsilon (NUMERICS.md H1).

#include "core/math.h"
#include "core/ray.h"
#include "geometry/numerics.h"

#include <bit>
#include <cstdint>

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

/// Wachter and Binder (Ray Tracing Gems ch. 6): the origin moves 256 ulps per
/// unit of normal in the float's integer representation, or by 1/65536 absolute
/// where |p| < 1/32 (ulps get too small there). No error tracking, but not scale
/// invariant: the absolute branch is the one NUMERICS.md N15 measures.
inline Vec3 offset_ray_origin_rtg6(Vec3 p, Vec3 n, Vec3 w) {
  constexpr float kOrigin = 1.f / 32.f, kFloatScale = 1.f / 65536.f, kIntScale = 256.f;
  if (glm::dot(w, n) < 0.f) n = -n;
  Vec3 po;
  for (int i = 0; i < 3; ++i) {
    const int32_t of = static_cast<int32_t>(kIntScale * n[i]);
    const int32_t bits = std::bit_cast<int32_t>(p[i]);
    const float moved = std::bit_cast<float>(bits + (p[i] < 0.f ? -of : of));
    po[i] = std::fabs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : moved;
  }
  return po;
}

/// Where a secondary ray leaving p in direction w starts under each spawn
/// policy: the error-bound offset (robust), the RTG6 ulp offset, or the unmoved
/// point (textbook, which relies on spawn_tmin instead). The one policy the
/// integrator and the stress suite share.
inline Vec3 spawn_origin(Numerics numerics, Vec3 p, Vec3 err, Vec3 n, Vec3 w) {
  if (numerics == Numerics::kRobust) [[likely]]
    return offset_ray_origin(p, err, n, w);
  return numerics == Numerics::kRtg6 ? offset_ray_origin_rtg6(p, n, w) : p;
}

/// The t_min a spawned ray carries: 0 where its origin was moved off the surface.
inline float spawn_tmin(Numerics numerics) {
  return numerics == Numerics::kTextbook ? kTextbookEpsilon : 0.f;
}

inline Ray spawn_ray(Numerics numerics, Vec3 p, Vec3 err, Vec3 n, Vec3 w, float tmax = kInfinity) {
  return {spawn_origin(numerics, p, err, n, w), w, spawn_tmin(numerics), tmax};
}

}  // namespace whitted
