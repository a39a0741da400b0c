#pragma once
// Ray/sphere intersection in the precise form of Haines et al., Ray Tracing Gems ch. 7.

#include "core/math.h"
#include "core/ray.h"

namespace whitted {

/// Closest root of |o + t d - c| = r in (tmin, tmax), or false.
/// Hearn & Baker's discriminant r^2 - |f - (f.d/d.d) d|^2 keeps r significant
/// when the sphere is far or small; the Numerical Recipes root pair avoids
/// cancellation in -b +- sqrt(disc).
bool intersect_sphere(const Ray& ray, Vec3 centre, float radius, float tmin, float tmax, float& t);

/// The hit point re-projected onto the sphere (pbrt-v4), and its error bound.
struct SpherePoint {
  Vec3 p;
  Vec3 error;
};
SpherePoint sphere_point(const Ray& ray, float t, Vec3 centre, float radius);

}  // namespace whitted
