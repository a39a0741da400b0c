#pragma once
// Infinite planes: unbounded, so tested beside the acceleration structure.

#include "core/math.h"
#include "core/ray.h"

namespace whitted {

/// Hit of the plane through `point` with unit `normal`, in (tmin, tmax).
inline bool intersect_plane(const Ray& ray, Vec3 point, Vec3 normal, float tmin, float tmax,
                            float& t) {
  float denom = glm::dot(ray.dir, normal);
  if (denom == 0.f) return false;
  float tt = glm::dot(point - ray.org, normal) / denom;
  if (!(tt > tmin && tt < tmax)) return false;
  t = tt;
  return true;
}

}  // namespace whitted
