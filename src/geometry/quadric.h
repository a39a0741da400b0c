#pragma once
// General quadrics A x^2 + B y^2 + C z^2 + D xy + E xz + F yz + G x + H y + I z + J = 0
// (POV-Ray's coefficient order), solved in their own local frame in double.

#include "core/aabb.h"
#include "core/math.h"
#include "core/ray.h"

#include <array>

namespace whitted {

struct Quadric {
  std::array<double, 10> coef{};  ///< A..J, local space
  DMat4 world_to_local{1.0};      ///< affine; includes the floating-origin rebase
  DMat3 normal_to_world{1.0};     ///< transpose of world_to_local's linear part
  DVec3 clip_lo{-INFINITY};       ///< local clip box (infinite: unbounded)
  DVec3 clip_hi{INFINITY};
  double radial_limit2 = -1.0;  ///< >= 0: also keep only x^2 + z^2 <= this (disc caps)

  bool bounded() const {
    return std::isfinite(clip_lo.x) && std::isfinite(clip_lo.y) && std::isfinite(clip_lo.z) &&
           std::isfinite(clip_hi.x) && std::isfinite(clip_hi.y) && std::isfinite(clip_hi.z);
  }
};

/// Builds the quadric whose local frame maps to world by `local_to_world`.
Quadric make_quadric(const std::array<double, 10>& coef, const DMat4& local_to_world, DVec3 clip_lo,
                     DVec3 clip_hi, double radial_limit2 = -1.0);

/// World-space box around the clipped quadric (the 8 clip-box corners mapped to world).
Aabb quadric_bounds(const Quadric& q, const DMat4& local_to_world);

/// Roots of a t^2 + b t + c = 0 in increasing order, computed without cancellation
/// (pbrt-v4 Quadratic). `a` below `degenerate_a` is treated as 0: the linear
/// root -c/b, or none when b is 0 too (never a NaN or infinite root).
int solve_quadratic(double a, double b, double c, double degenerate_a, double roots[2]);

/// Closest hit in (tmin, tmax) that lies inside the clip region. `textbook`
/// solves with the plain quadratic formula (the stress suite's baseline).
bool intersect_quadric(const Ray& ray, const Quadric& q, float tmin, float tmax, float& t,
                       bool textbook = false);

/// Bound on the rounding error of the point o + t d (t itself is computed in
/// double on the float ray, so this dominates for quadrics and planes).
inline Vec3 ray_point_error(const Ray& ray, float t) {
  return gamma(4) * (abs(ray.org) + abs(t * ray.dir));
}

/// Unit outward normal (the gradient's direction) at the hit at distance t.
/// At a point where the gradient vanishes (a cone's apex) returns -ray.dir.
Vec3 quadric_normal(const Quadric& q, const Ray& ray, float t);

}  // namespace whitted
