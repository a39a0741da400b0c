#pragma once
// Ray/sphere intersection in the precise form of Haines et al., Ray Tracing Gems ch. 7.

#include "core/math.h"
#include "core/ray.h"

namespace whitted {

/// Closest root of |o + t d - c| = r in (tmin, tmax), or false.
/// Hearn & Baker's discriminant r^2 - |v|^2, v = f - (f.d/d.d) d, keeps r
/// significant when the sphere is far or small; the Numerical Recipes root pair
/// avoids cancellation in -b +- sqrt(disc). Evaluated in double.
bool intersect_sphere(const Ray& ray, Vec3 centre, float radius, float tmin, float tmax, float& t);

/// The hit point re-projected onto the sphere (pbrt-v4), its error bound and
/// the unit outward normal there.
struct SpherePoint {
  Vec3 p;
  Vec3 error;
  Vec3 normal;
};
SpherePoint sphere_point(const Ray& ray, float t, Vec3 centre, float radius);

}  // namespace whitted
