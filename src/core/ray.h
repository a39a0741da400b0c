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

}  // namespace whitted
