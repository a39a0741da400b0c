#pragma once
// A ray segment [tmin, tmax] with its precomputed reciprocal direction.

#include "core/math.h"

namespace whitted {

enum class RayKind : uint8_t { kCamera, kShadow, kReflection, kRefraction, kCount };

struct Ray {
  Vec3 org;
  Vec3 dir;
  float tmin = 0.f;
  float tmax = kInfinity;

  Vec3 at(float t) const { return org + t * dir; }
};

/// A ray a structure can walk: finite origin and direction, and a direction
/// with at least one normal (not subnormal) component. A zero or NaN direction
/// would make every slab NaN (0 x inf) and visit the whole tree; one made only
/// of subnormals cannot be normalised (1/|d| overflows) and its 1/d is inf on
/// every axis, so slab tests could only guess (NUMERICS.md N11, H10).
inline bool is_traceable(const Ray& r) {
  if (!std::isfinite(r.org.x) || !std::isfinite(r.org.y) || !std::isfinite(r.org.z) ||
      !std::isfinite(r.dir.x) || !std::isfinite(r.dir.y) || !std::isfinite(r.dir.z))
    return false;
  constexpr float kSmallestNormal = std::numeric_limits<float>::min();
  return std::fabs(r.dir.x) >= kSmallestNormal || std::fabs(r.dir.y) >= kSmallestNormal ||
         std::fabs(r.dir.z) >= kSmallestNormal;
}

}  // namespace whitted
