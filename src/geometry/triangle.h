#pragma once
// Watertight ray/triangle intersection (Woop, Benthin, Wald, JCGT 2013).

#include "core/math.h"
#include "core/prepared_ray.h"
#include "core/ray.h"

namespace whitted {

struct TriangleHit {
  float t;
  float b0, b1, b2;
};

/// Closest intersection of `ray` with triangle (p0, p1, p2) in (0, tmax).
/// Watertight: shared edges and vertices of a closed mesh never let a ray
/// through. Two-sided. Degenerate (zero-area) triangles never hit.
bool intersect_triangle(const PreparedRay& ray, Vec3 p0, Vec3 p1, Vec3 p2, float tmax,
                        TriangleHit& out);
inline bool intersect_triangle(const Ray& ray, Vec3 p0, Vec3 p1, Vec3 p2, float tmax,
                               TriangleHit& out) {
  return intersect_triangle(PreparedRay(ray), p0, p1, p2, tmax, out);
}

/// Conservative bound on the rounding error of the hit point b0 p0 + b1 p1 + b2 p2
/// (pbrt-v4: gamma(7) sum |b_i p_i|).
inline Vec3 triangle_point_error(const TriangleHit& h, Vec3 p0, Vec3 p1, Vec3 p2) {
  return gamma(7) * (abs(h.b0 * p0) + abs(h.b1 * p1) + abs(h.b2 * p2));
}

}  // namespace whitted
