#pragma once
// The textbook primitive tests (NUMERICS.md H2, H3, H4), kept as the baseline the
// stress suite measures the robust paths against. Not used unless asked for.

#include "core/math.h"
#include "core/ray.h"
#include "geometry/triangle.h"

namespace whitted {

/// Moller-Trumbore in float: u, v and t each rounded their own way, so a ray
/// through a shared edge can miss both triangles. `eps` widens the barycentric
/// range (0: none; the "MT + epsilon" variant uses 1e-6).
bool intersect_triangle_mt(const Ray& ray, Vec3 p0, Vec3 p1, Vec3 p2, float tmin, float tmax,
                           TriangleHit& out, float eps = 0.f);

/// The sphere as first taught: b^2 - (|f|^2 - r^2) and (-b +- sqrt(disc)) / a,
/// which loses r once r^2 / |f|^2 nears float epsilon.
bool intersect_sphere_naive(const Ray& ray, Vec3 centre, float radius, float tmin, float tmax,
                            float& t);

/// The quadratic formula without the degenerate-leading-coefficient check or the
/// cancellation-free root pair.
int solve_quadratic_naive(double a, double b, double c, double roots[2]);

}  // namespace whitted
